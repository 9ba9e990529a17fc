# twintag_localizer: the ROS 1 node that replaces amcl. Plumbing only: the
# logic is twintag_live. Built with TWINTAG_WITH_ROS_NODE.
add_library(twintag_ros_node STATIC src/conversions.cc src/node_params.cc src/localizer_node.cc)
target_include_directories(twintag_ros_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(twintag_ros_node
  PUBLIC twintag::live twintag::ros_msgs ROS1::node
  PRIVATE twintag_warnings opencv_imgproc opencv_imgcodecs)

add_executable(twintag_localizer src/main.cc)
target_link_libraries(twintag_localizer PRIVATE twintag_ros_node twintag_warnings)

# A ROS package folder in the build tree, so roslaunch finds the node:
# ROS_PACKAGE_PATH=build/ros roslaunch twintag_localizer twintag_localizer.launch
set(_package_dir ${CMAKE_BINARY_DIR}/ros/twintag_localizer)
set_target_properties(twintag_localizer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${_package_dir})
configure_file(package.xml ${_package_dir}/package.xml COPYONLY)
configure_file(launch/twintag_localizer.launch ${_package_dir}/launch/twintag_localizer.launch COPYONLY)
