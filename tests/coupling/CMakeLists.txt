deal_ii_pickup_tests()
riprap_label_picked_up_tests()
