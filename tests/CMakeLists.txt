# deal.II-style tests: name.cc (linked to the library) or name.prm (run by riprap),
# each with name[.mpirun=N].output; plus script tests for whole runs and bad input.
set(TEST_LIBRARIES riprap_lib)
set(TEST_TARGET riprap)
set(TEST_MPI_RANK_LIMIT 2)
set(TEST_TIME_LIMIT 900)
# The validation scenes (label long) may run up to an hour and a half each (the longest,
# case 6 of Table 1 at 12 cells per diameter, about an hour on 2 cores).
set(VALIDATION_TIME_LIMIT 5400)
# Tests that reuse the ready scenes of parameter_files/ find them here.
add_compile_definitions(RIPRAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# deal.II 9.4 sets LABEL where ctest reads LABELS; label the tests a folder picked up.
# Names containing _long are validation runs, the rest form the quick (CI) set.
function(riprap_label_picked_up_tests)
  get_property(tests_here DIRECTORY PROPERTY TESTS)
  foreach(test ${tests_here})
    if(test MATCHES "_long")
      set_tests_properties(${test} PROPERTIES LABELS long)
    else()
      set_tests_properties(${test} PROPERTIES LABELS quick)
    endif()
    set_tests_properties(${test} PROPERTIES ENVIRONMENT
      "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  endforeach()
endfunction()

foreach(module core dem fluid two_phase coupling study)
  add_subdirectory(${module})
endforeach()

set(RIPRAP_TEST_ENV OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
  OMPI_MCA_rmaps_base_oversubscribe=1)

# Each bad input file must stop with exit code 1 and the message it expects.
add_test(NAME input/bad_input
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/input/check_bad_input.sh
          $<TARGET_FILE:riprap> ${CMAKE_CURRENT_SOURCE_DIR}/input)
set_tests_properties(input/bad_input PROPERTIES LABELS quick ENVIRONMENT "${RIPRAP_TEST_ENV}")

add_test(NAME input/parameters_doc_current
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/input/check_parameter_doc.sh
          $<TARGET_FILE:riprap> ${CMAKE_SOURCE_DIR}/doc/parameters.md)
set_tests_properties(input/parameters_doc_current PROPERTIES LABELS quick)

# SIGTERM writes a checkpoint; the resumed run continues the CSV exactly.
add_test(NAME io/signal_restart
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/io/check_signal_restart.sh $<TARGET_FILE:riprap>)
set_tests_properties(io/signal_restart PROPERTIES LABELS quick ENVIRONMENT "${RIPRAP_TEST_ENV}")

# The momentum operator without a matrix agrees with the assembled one.
add_test(NAME fluid/matrix_free_momentum
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fluid/check_matrix_free_momentum.sh
          $<TARGET_FILE:riprap> ${CMAKE_CURRENT_SOURCE_DIR}/scenes/dam_break_band_3d.prm)
set_tests_properties(fluid/matrix_free_momentum PROPERTIES LABELS quick
  ENVIRONMENT "${RIPRAP_TEST_ENV}")

# A run whose stable step falls below 'min time step' stops with its reason.
add_test(NAME core/diverged_run
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/core/check_diverged_run.sh $<TARGET_FILE:riprap>
          ${CMAKE_SOURCE_DIR}/parameter_files/dam_break_2d.prm)
set_tests_properties(core/diverged_run PROPERTIES LABELS quick ENVIRONMENT "${RIPRAP_TEST_ENV}")

# summary.json against the run it summarises; quantities outside their tolerance.
add_test(NAME study/run_summary
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/study/check_run_summary.py $<TARGET_FILE:riprap>
          ${CMAKE_CURRENT_SOURCE_DIR}/scenes/dam_break_band.prm)
set_tests_properties(study/run_summary PROPERTIES LABELS quick ENVIRONMENT "${RIPRAP_TEST_ENV}")

# `riprap study`: the table with failed runs in it, orders, a resumed study.
add_test(NAME study/study
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/study/check_study.py $<TARGET_FILE:riprap>
          ${CMAKE_SOURCE_DIR}/parameter_files/studies/cylinder_2d1.prm)
set_tests_properties(study/study PROPERTIES LABELS quick ENVIRONMENT "${RIPRAP_TEST_ENV}")

# Whole scenes whose end-of-run checks assert published or exact values.
file(GLOB scene_files ${CMAKE_CURRENT_SOURCE_DIR}/scenes/*.prm)
foreach(scene ${scene_files})
  get_filename_component(name ${scene} NAME_WE)
  set(test_dir ${CMAKE_CURRENT_BINARY_DIR}/scenes/${name})
  file(MAKE_DIRECTORY ${test_dir})
  add_test(NAME scenes/${name} COMMAND $<TARGET_FILE:riprap> ${scene}
    WORKING_DIRECTORY ${test_dir})
  if(name MATCHES "_long$")
    set_tests_properties(scenes/${name} PROPERTIES LABELS long
      TIMEOUT ${VALIDATION_TIME_LIMIT})
  else()
    set_tests_properties(scenes/${name} PROPERTIES LABELS quick TIMEOUT ${TEST_TIME_LIMIT})
  endif()
  set_tests_properties(scenes/${name} PROPERTIES ENVIRONMENT "${RIPRAP_TEST_ENV}")
endforeach()

# The particle band with the Kelly indicator beside it: the initial adaptations refine
# the band alone (the velocity does not exist yet; asking Kelly there crashed), then
# Kelly refines beyond the band's cells.
set(test_dir ${CMAKE_CURRENT_BINARY_DIR}/scenes/particle_band_and_kelly)
file(MAKE_DIRECTORY ${test_dir})
add_test(NAME scenes/particle_band_and_kelly
  COMMAND mpirun -np 2 $<TARGET_FILE:riprap>
          ${CMAKE_CURRENT_SOURCE_DIR}/scenes/small_sphere_coarse_cells.prm
          --set "refinement/indicators = particle surface, kelly velocity"
          --set "simulation/end time = 6e-4"
          --set "quantities of interest/checks = min cells 2500 3500; max cells 3500 6000"
  WORKING_DIRECTORY ${test_dir})
set_tests_properties(scenes/particle_band_and_kelly PROPERTIES LABELS quick
  ENVIRONMENT "${RIPRAP_TEST_ENV}" TIMEOUT ${TEST_TIME_LIMIT})

# The paper's rock pile, formed dry in two stages (ready scenes, the second with its
# checks of the pile's shape; label long).
add_test(NAME dem/rock_pile_formation_long
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dem/check_pile_formation.sh $<TARGET_FILE:riprap>
          ${CMAKE_SOURCE_DIR}/parameter_files/rock_pile)
set_tests_properties(dem/rock_pile_formation_long PROPERTIES LABELS long
  ENVIRONMENT "${RIPRAP_TEST_ENV}" TIMEOUT ${TEST_TIME_LIMIT})

# The paper's dam-break wave on the rock pile over its first second (label long: about
# three hours on 2 cores).
add_test(NAME coupling/rock_pile_wave_long
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/coupling/check_rock_pile_wave.sh $<TARGET_FILE:riprap>
          ${CMAKE_SOURCE_DIR}/parameter_files/rock_pile_dam_break.prm)
set_tests_properties(coupling/rock_pile_wave_long PROPERTIES LABELS long
  ENVIRONMENT "${RIPRAP_TEST_ENV}" TIMEOUT 14400)

# The paper's settling cases (Table 1, its clumps and disks), the two spheres' drafting,
# kissing and tumbling, and spheres at the extremes of the Reynolds number: ready scenes
# with their own checks, on 2 ranks (label long).
file(GLOB validation_scenes ${CMAKE_SOURCE_DIR}/parameter_files/settling/*.prm
     ${CMAKE_SOURCE_DIR}/parameter_files/disks/*.prm
     ${CMAKE_SOURCE_DIR}/parameter_files/dkt_two_spheres.prm
     ${CMAKE_CURRENT_SOURCE_DIR}/extremes/*.prm)
foreach(scene ${validation_scenes})
  get_filename_component(name ${scene} NAME_WE)
  set(test_dir ${CMAKE_CURRENT_BINARY_DIR}/scenes/${name}_long)
  file(MAKE_DIRECTORY ${test_dir})
  add_test(NAME scenes/${name}_long
    COMMAND mpirun -np 2 $<TARGET_FILE:riprap> ${scene} WORKING_DIRECTORY ${test_dir})
  set_tests_properties(scenes/${name}_long PROPERTIES LABELS long
    ENVIRONMENT "${RIPRAP_TEST_ENV}" TIMEOUT ${VALIDATION_TIME_LIMIT})
endforeach()

# A settling scene of parameter_files/settling/ with overrides (the trailing arguments)
# and its own check, on 2 ranks (label long).
function(riprap_settling_test name scene check)
  set(test_dir ${CMAKE_CURRENT_BINARY_DIR}/scenes/${name}_long)
  file(MAKE_DIRECTORY ${test_dir})
  set(overrides)
  foreach(override ${ARGN})
    list(APPEND overrides --set "${override}")
  endforeach()
  add_test(NAME scenes/${name}_long
    COMMAND mpirun -np 2 $<TARGET_FILE:riprap>
            ${CMAKE_SOURCE_DIR}/parameter_files/settling/${scene} ${overrides}
            --set "quantities of interest/checks = ${check}"
    WORKING_DIRECTORY ${test_dir})
  set_tests_properties(scenes/${name}_long PROPERTIES LABELS long
    ENVIRONMENT "${RIPRAP_TEST_ENV}" TIMEOUT ${VALIDATION_TIME_LIMIT})
endfunction()

# Case 6 of Table 1 from the air at 12 cells per diameter (the overrides that
# scripts/validate_settling --resolutions 12 makes): its mean speed within 10 % of
# Eq. 39's terminal speed slowed by the box's walls (0.1414 m/s), as at 8.
riprap_settling_test(table1_case6_air_12 table1_case6_air.prm
  "mean clump_0_velocity_z -0.15556 -0.12727 after 0.16 until 0.1998; min volume_balance -1e-12 1e-12; max volume_balance -1e-12 1e-12; max max_speed 0 5"
  "mesh/repetitions = 15, 15, 30"
  "refinement/max level = 3"
  "refinement/free surface max level = 1"
)

# Table 1 in the wide boxes of scripts/validate_settling (40 d, where Eq. 39 holds), at
# the resolution and step that bring each within the issue's 5 %: the mean speed over the
# last fifth such that C_d (Eq. 37) is within 5 % of Eq. 39 at its Re. The overrides are
# those that validate_settling --boxes wide [--resolutions 12] makes; the bounds are
# settling.unbounded_velocity(..., drag_factor = 0.95 and 1.05), rounded inwards.

riprap_settling_test(table1_case1_wide table1_case1.prm "mean clump_0_velocity_z -0.050202 -0.045642 after 1.6 until 1.998"
  "mesh/box = 0, 0, 0 : 0.4, 0.4, 0.4"
  "particles/insertion one/positions = 0.2, 0.2, 0.32"
  "simulation/end time = 2"
  "refinement/max level = 6"
)
riprap_settling_test(table1_case2_wide table1_case2.prm "mean clump_0_velocity_z -0.10087 -0.091934 after 1.2 until 1.4985"
  "mesh/box = 0, 0, 0 : 0.4, 0.4, 0.6"
  "particles/insertion one/positions = 0.2, 0.2, 0.52"
  "simulation/end time = 1.5"
  "refinement/max level = 5"
)
riprap_settling_test(table1_case3_wide table1_case3.prm "mean clump_0_velocity_z -0.25853 -0.23888 after 1.6 until 1.998"
  "mesh/box = 0, 0, 0 : 1.6, 1.6, 1.6"
  "particles/insertion one/positions = 0.8, 0.8, 1.28"
  "simulation/end time = 2"
  "refinement/max level = 6"
  "simulation/max cfl = 0.25"
)
# Case 4 at 12 cells per diameter is +5.00 % with the band of 2 cells, +4.86 % with 4.
riprap_settling_test(table1_case4_wide_12 table1_case4.prm "mean clump_0_velocity_z -0.051772 -0.04836 after 0.4 until 0.4995"
  "mesh/box = 0, 0, 0 : 0.04, 0.04, 0.08"
  "particles/insertion one/positions = 0.02, 0.02, 0.072"
  "simulation/end time = 0.5"
  "mesh/repetitions = 15, 15, 30"
  "refinement/max level = 5"
  "refinement/particle band cells = 4"
)
riprap_settling_test(table1_case5_wide_12 table1_case5.prm "mean clump_0_velocity_z -0.1034 -0.096872 after 0.32 until 0.3996"
  "mesh/box = 0, 0, 0 : 0.04, 0.04, 0.08"
  "particles/insertion one/positions = 0.02, 0.02, 0.072"
  "simulation/end time = 0.4"
  "mesh/repetitions = 15, 15, 30"
  "refinement/max level = 5"
)
# Case 6 (Re 290): at 8 cells per diameter on 2 ranks its path left the axis and C_d
# rose to +12.8 % on the coarse wake (+4.8 % with the wake band); at 12 with the wake band
# it stays on the axis at -3.0 %, steady from 0.6 s on.
riprap_settling_test(table1_case6_wide_12 table1_case6.prm "mean clump_0_velocity_z -0.1548 -0.14557 after 0.56 until 0.6993"
  "mesh/box = 0, 0, 0 : 0.08, 0.08, 0.16"
  "particles/insertion one/positions = 0.04, 0.04, 0.144"
  "simulation/end time = 0.7"
  "mesh/repetitions = 15, 15, 30"
  "refinement/max level = 5"
  "refinement/indicators = particle surface, particle wake"
)

# Clumps in a two-phase surge: 1 rank against 2, and stopped and resumed.
add_test(NAME coupling/wave_on_rocks_agreement
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/coupling/check_wave_on_rocks.sh $<TARGET_FILE:riprap>
          ${CMAKE_CURRENT_SOURCE_DIR}/scenes/wave_on_rocks.prm)
set_tests_properties(coupling/wave_on_rocks_agreement PROPERTIES LABELS quick
  ENVIRONMENT "${RIPRAP_TEST_ENV}" TIMEOUT ${TEST_TIME_LIMIT})

# A scene of particles starts from another's final clump state where that one ended.
add_test(NAME io/clump_state_file
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/io/check_clump_state.sh $<TARGET_FILE:riprap>
          ${CMAKE_CURRENT_SOURCE_DIR}/dem/falling_rocks.prm)
set_tests_properties(io/clump_state_file PROPERTIES LABELS quick ENVIRONMENT "${RIPRAP_TEST_ENV}")

# A scene of particles only, interrupted and resumed, continues exactly.
add_test(NAME io/dem_restart
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/io/check_dem_restart.sh $<TARGET_FILE:riprap>
          ${CMAKE_CURRENT_SOURCE_DIR}/dem/falling_rocks.prm)
set_tests_properties(io/dem_restart PROPERTIES LABELS quick ENVIRONMENT "${RIPRAP_TEST_ENV}")
