# twintag_ros_msgs: ROS 1 messages <-> twintag::rosmsg's plain ones, for the
# ROS 1 bag import and export and the live ROS 1 node. The only twintag
# header that names ROS 1 types; only ROS modules include it.
twintag_add_library(twintag_ros_msgs
  SRCS
    src/ros1_conversion.cc
  PUBLIC_LINK twintag::rosmsg ROS1::bag)
