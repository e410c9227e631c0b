#include <riprap/scene/quantity_post_processor.h>

#include <algorithm>

namespace riprap {
  namespace {
    /// The largest or smallest value in the window, or the time of its row.
    template <bool largest, bool time_of>
    class Extreme : public QuantityPostProcessor
    {
    public:
      using QuantityPostProcessor::QuantityPostProcessor;

      double evaluate(const CsvSeries &series) const override
      {
        const auto rows    = window(series);
        const auto extreme = largest
                               ? std::max_element(rows.values.begin(), rows.values.end())
                               : std::min_element(rows.values.begin(), rows.values.end());
        return time_of ? rows.times[extreme - rows.values.begin()] : *extreme;
      }
    };

    const bool registered =
      register_post_processor<Extreme<true, false>>("max", "the largest value") &&
      register_post_processor<Extreme<false, false>>("min", "the smallest value") &&
      register_post_processor<Extreme<true, true>>(
        "time_of_max", "the time of the largest value (the first, if repeated)") &&
      register_post_processor<Extreme<false, true>>(
        "time_of_min", "the time of the smallest value (the first, if repeated)");
  } // namespace
} // namespace riprap
