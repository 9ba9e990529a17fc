# twintag_calib: camera intrinsics from aprilgrid views and the camera's
# mounting on a tracked rig (hand-eye); Ceres and OpenCV PRIVATE.
twintag_add_library(twintag_calib
  SRCS
    src/aprilgrid.cc
    src/board_detector.cc
    src/board_views.cc
    src/x_junction.cc
    src/camera_calibration.cc
    src/calibration_report.cc
    src/hand_eye.cc
    src/mounting_file.cc
  PUBLIC_LINK twintag::tagdb twintag::common
  PRIVATE_LINK opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d Threads::Threads Ceres::ceres)
target_include_directories(twintag_calib SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
