# twintag_tagdb: the tag database format, tag families and geometry
# (later: detection and the Ceres survey; Ceres stays PRIVATE).
twintag_add_library(twintag_tagdb
  SRCS
    src/tag_family.cc
    src/tag_database.cc
    src/detector.cc
    src/tag_pose.cc
  PUBLIC_LINK twintag::common
  PRIVATE_LINK apriltag::apriltag apriltag::apriltag-utils opencv_core opencv_calib3d)
target_include_directories(twintag_tagdb SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
