# Debian 12's ROS 1 (ros_comm 1.15) libraries, as one imported target:
#   ROS1::bag   rosbag_storage, roscpp_serialization, rostime, tf2 and the
#               message headers (sensor_msgs, nav_msgs, geometry_msgs, tf2_msgs).
# Debian's catkin/ament CMake configs run their own Python packages at
# configure time (and fail under any other python3 first on PATH), so the
# headers and libraries are found directly. Sets ROS1_FOUND.

set(_ros1_include_vars)
macro(_ros1_find_header var header)
  find_path(${var} ${header} PATH_SUFFIXES ${ARGN})
  list(APPEND _ros1_include_vars ${var})
endmacro()
_ros1_find_header(ROS1_ROSBAG_INCLUDE_DIR rosbag/bag.h)
_ros1_find_header(ROS1_SENSOR_MSGS_INCLUDE_DIR sensor_msgs/LaserScan.h)
_ros1_find_header(ROS1_NAV_MSGS_INCLUDE_DIR nav_msgs/Odometry.h)
_ros1_find_header(ROS1_TF2_MSGS_INCLUDE_DIR tf2_msgs/TFMessage.h)
_ros1_find_header(ROS1_TF2_INCLUDE_DIR tf2/buffer_core.h)
_ros1_find_header(ROS1_ROSLZ4_INCLUDE_DIR roslz4/lz4s.h)
_ros1_find_header(ROS1_BZIP2_INCLUDE_DIR bzlib.h)
# rosbag/bag.h includes pluginlib, which Debian installs one level deeper.
_ros1_find_header(ROS1_PLUGINLIB_INCLUDE_DIR pluginlib/class_loader.hpp pluginlib)
_ros1_find_header(ROS1_CLASS_LOADER_INCLUDE_DIR class_loader/multi_library_class_loader.hpp class_loader)
_ros1_find_header(ROS1_RCPPUTILS_INCLUDE_DIR rcpputils/shared_library.hpp rcpputils)
_ros1_find_header(ROS1_RCUTILS_INCLUDE_DIR rcutils/types.h rcutils)
_ros1_find_header(ROS1_AMENT_INDEX_INCLUDE_DIR ament_index_cpp/get_resource.hpp ament_index_cpp)

set(_ros1_library_vars)
foreach(lib rosbag_storage roscpp_serialization rostime cpp_common console_bridge tf2 roslz4 bz2 boost_filesystem)
  string(TOUPPER ${lib} _upper)
  find_library(ROS1_${_upper}_LIBRARY ${lib})
  list(APPEND _ros1_library_vars ROS1_${_upper}_LIBRARY)
endforeach()

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(ROS1 REQUIRED_VARS ${_ros1_include_vars} ${_ros1_library_vars})

if(ROS1_FOUND AND NOT TARGET ROS1::bag)
  add_library(ROS1::bag INTERFACE IMPORTED)
  set(_dirs)
  foreach(var ${_ros1_include_vars})
    list(APPEND _dirs ${${var}})
  endforeach()
  list(REMOVE_DUPLICATES _dirs)
  # The compiler's own directory: as -isystem it breaks #include_next.
  list(REMOVE_ITEM _dirs /usr/include)
  set(_libs)
  foreach(var ${_ros1_library_vars})
    list(APPEND _libs ${${var}})
  endforeach()
  set_target_properties(ROS1::bag PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${_dirs}"
    INTERFACE_LINK_LIBRARIES "${_libs}")
endif()

# ROS1::node  what a live node needs on top: roscpp, tf2_ros, message
# filters, image_transport, cv_bridge, diagnostic_updater and the service
# headers. Sets ROS1_NODE_FOUND (not required for ROS1_FOUND).
set(_ros1_node_include_vars)
foreach(pair "ROSCPP;ros/ros.h" "TF2_ROS;tf2_ros/transform_listener.h" "MESSAGE_FILTERS;message_filters/subscriber.h"
             "IMAGE_TRANSPORT;image_transport/image_transport.h" "CV_BRIDGE;cv_bridge/cv_bridge.h"
             "DIAGNOSTIC_UPDATER;diagnostic_updater/diagnostic_updater.h" "STD_SRVS;std_srvs/Empty.h"
             "NAV_MSGS_SRV;nav_msgs/GetMap.h" "XMLRPCPP;XmlRpcValue.h")
  list(GET pair 0 _name)
  list(GET pair 1 _header)
  find_path(ROS1_${_name}_INCLUDE_DIR ${_header} PATH_SUFFIXES xmlrpcpp)
  list(APPEND _ros1_node_include_vars ROS1_${_name}_INCLUDE_DIR)
endforeach()
set(_ros1_node_library_vars)
foreach(lib roscpp rosconsole xmlrpcpp tf2_ros message_filters image_transport cv_bridge diagnostic_updater
            boost_system boost_thread)
  string(TOUPPER ${lib} _upper)
  find_library(ROS1_NODE_${_upper}_LIBRARY ${lib})
  list(APPEND _ros1_node_library_vars ROS1_NODE_${_upper}_LIBRARY)
endforeach()
set(ROS1_NODE_FOUND ON)
foreach(var ${_ros1_node_include_vars} ${_ros1_node_library_vars})
  if(NOT ${var})
    set(ROS1_NODE_FOUND OFF)
  endif()
endforeach()
if(ROS1_FOUND AND ROS1_NODE_FOUND AND NOT TARGET ROS1::node)
  add_library(ROS1::node INTERFACE IMPORTED)
  set(_dirs)
  foreach(var ${_ros1_node_include_vars})
    list(APPEND _dirs ${${var}})
  endforeach()
  list(REMOVE_DUPLICATES _dirs)
  list(REMOVE_ITEM _dirs /usr/include)
  set(_libs ROS1::bag)
  foreach(var ${_ros1_node_library_vars})
    list(APPEND _libs ${${var}})
  endforeach()
  set_target_properties(ROS1::node PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${_dirs}"
    INTERFACE_LINK_LIBRARIES "${_libs}")
endif()
