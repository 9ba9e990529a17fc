# twintag_tagdb: the tag database format, tag families and geometry
# detection, IPPE, the Ceres bundle adjustment and the survey (Ceres PRIVATE).
twintag_add_library(twintag_tagdb
  SRCS
    src/tag_family.cc
    src/gray_image.cc
    src/detection_drawing.cc
    src/tag_database.cc
    src/corner_refinement.cc
    src/template_fit.cc
    src/detector.cc
    src/tag_pose.cc
    src/image_detection.cc
    src/bundle_adjustment.cc
    src/survey.cc
    src/apriltag_ros_export.cc
  PUBLIC_LINK twintag::common
  PRIVATE_LINK apriltag::apriltag apriltag::apriltag-utils opencv_core opencv_imgproc opencv_calib3d opencv_imgcodecs Threads::Threads Ceres::ceres)
target_include_directories(twintag_tagdb SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
