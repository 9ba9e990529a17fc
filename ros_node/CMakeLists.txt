# twintag_localizer: the ROS 1 node that replaces amcl. Plumbing only: the
# logic is twintag_live. Built with TWINTAG_WITH_ROS_NODE.
add_library(twintag_ros_node STATIC src/conversions.cc src/node_params.cc src/localizer_node.cc)
target_include_directories(twintag_ros_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(twintag_ros_node
  PUBLIC twintag::live twintag::ros_msgs ROS1::node
  PRIVATE twintag_warnings opencv_imgproc opencv_imgcodecs)

add_executable(twintag_localizer src/main.cc)
target_link_libraries(twintag_localizer PRIVATE twintag_ros_node twintag_warnings)
