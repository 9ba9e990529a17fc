# twintag_evaluation: the metrics, in one home: ATE against ground truth, the
# SLAM benchmark's relations (Kümmerle et al. 2009), map-vs-truth-map
# comparison, scoring a localization run against truth, and a tag survey
# against a known layout. Used by jobs,
# tools, tests and benchmarks; no runtime code depends on it.
twintag_add_library(twintag_evaluation
  SRCS
    src/ate.cc
    src/relations.cc
    src/relation_scan_check.cc
    src/scan_alignment.cc
    src/map_comparison.cc
    src/run_scoring.cc
    src/tag_layout.cc
  PUBLIC_LINK twintag::mapping twintag::tagdb twintag::common
  PRIVATE_LINK opencv_core opencv_imgproc opencv_imgcodecs)
target_include_directories(twintag_evaluation SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
