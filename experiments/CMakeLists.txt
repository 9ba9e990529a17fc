# twintag_experiments: the paper's experiments (factory, trap, distance,
# multitag) run end to end on the bundled worlds: simulate, localize, score,
# plot. Joins sim, localization and report.
twintag_add_library(twintag_experiments
  SRCS
    src/experiment.cc
    src/experiment_support.cc
    src/baseline_fixes.cc
    src/startup_experiment.cc
    src/distance_experiment.cc
    src/multitag_experiment.cc
  PUBLIC_LINK twintag::common
  PRIVATE_LINK twintag::replay twintag::evaluation twintag::report twintag::sim twintag::localization twintag::mapping twintag::tagdb)
target_compile_definitions(twintag_experiments PRIVATE TWINTAG_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
