<?xml version="1.0"?>
<!-- Lets roslaunch find the node: the build puts this file, the launch file and
     the executable in build/ros/twintag_localizer; add build/ros to
     ROS_PACKAGE_PATH. -->
<package format="2">
  <name>twintag_localizer</name>
  <version>0.1.0</version>
  <description>AMCL with dual-AprilTag start-up and kidnap recovery (twintag), in amcl's place.</description>
  <maintainer email="twintag@example.com">twintag</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>cmake</buildtool_depend>
</package>
