# twintag_rosbag_io: ROS 1 bags in and out (Debian's librosbag). Built only
# with TWINTAG_WITH_ROS; ROS headers stay private to this target.
twintag_add_library(twintag_rosbag_io
  SRCS
    src/bag_import.cc
    src/bag_export.cc
    src/bag_preflight.cc
    src/topic_selection.cc
    src/transform_tree.cc
    src/work_pool.cc
  PUBLIC_LINK twintag::common Eigen3::Eigen
  PRIVATE_LINK twintag::ros_msgs ROS1::bag Threads::Threads opencv_core opencv_imgproc opencv_imgcodecs)
target_include_directories(twintag_rosbag_io SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
