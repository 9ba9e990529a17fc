# twintag_rosbag_io: ROS bags in and out. ROS 2 recordings (rosbag2: MCAP,
# sqlite3) always; ROS 1 bags (Debian's librosbag) with TWINTAG_WITH_ROS.
# Every message passes through twintag::rosmsg's plain types, so both paths
# share one owner for each convention. ROS headers stay private here.
set(_sources
  src/bag_import.cc
  src/bag_export.cc
  src/dataset_messages.cc
  src/ros2_source.cc
  src/ros2_export.cc
  src/topic_selection.cc
  src/transform_tree.cc
  src/work_pool.cc)
set(_private_links twintag::rosmsg twintag::rosbag2 Threads::Threads opencv_core opencv_imgproc opencv_imgcodecs)
if(TWINTAG_WITH_ROS)
  list(APPEND _sources src/ros1_source.cc src/ros1_export.cc src/bag_preflight.cc)
  list(APPEND _private_links twintag::ros_msgs ROS1::bag)
endif()
twintag_add_library(twintag_rosbag_io
  SRCS ${_sources}
  PUBLIC_LINK twintag::common Eigen3::Eigen
  PRIVATE_LINK ${_private_links})
target_include_directories(twintag_rosbag_io SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
if(TWINTAG_WITH_ROS)
  target_compile_definitions(twintag_rosbag_io PRIVATE TWINTAG_WITH_ROS=1)
endif()
