# twintag_ros_msgs: ROS 1 messages <-> twintag types (LaserScan conventions,
# Image / CompressedImage, CameraInfo), one owner for the bag import and
# export and the live node. The only twintag headers that name ROS types;
# only ROS modules include them.
twintag_add_library(twintag_ros_msgs
  SRCS
    src/scan_grid.cc
    src/image_conversion.cc
    src/camera_info_conversion.cc
  PUBLIC_LINK twintag::common ROS1::bag opencv_core
  PRIVATE_LINK opencv_imgproc opencv_imgcodecs)
target_include_directories(twintag_ros_msgs SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
