# twintag_rosmsg: the ROS messages twintag uses as plain structs, their CDR
# codec (ROS 2's wire and bag format), names, definitions and type hashes,
# and the conventions shared by every ROS path (beam grids, REP 117, image
# encodings, CameraInfo). No ROS, no storage, no node code: built always.
twintag_add_library(twintag_rosmsg
  SRCS
    src/cdr.cc
    src/type_support.cc
    src/sha256.cc
    src/scan_grid.cc
    src/image_conversion.cc
    src/camera_info_conversion.cc
  PUBLIC_LINK twintag::common opencv_core
  PRIVATE_LINK opencv_imgproc opencv_imgcodecs)
target_include_directories(twintag_rosmsg SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
