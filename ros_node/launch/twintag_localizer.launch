<!-- twintag_localizer in amcl's place, for a robot with /scan, odom -> base_link
     in tf, and /camera/image_raw + /camera/camera_info (the camera mount
     base_link -> camera optical frame in /tf_static, e.g. from the URDF).
     ROS_PACKAGE_PATH=$PWD/build/ros:$ROS_PACKAGE_PATH \
       roslaunch twintag_localizer twintag_localizer.launch map_yaml:=$PWD/map.yaml tag_db:=$PWD/tags.yaml -->
<launch>
  <arg name="map_yaml"/>
  <arg name="tag_db" default=""/>
  <arg name="pose_file" default="$(env HOME)/.ros/twintag_pose.yaml"/>

  <node name="amcl" pkg="twintag_localizer" type="twintag_localizer" output="screen" required="true">
    <remap from="image" to="/camera/image_raw"/>
    <param name="map_yaml" value="$(arg map_yaml)"/>
    <param name="tag_db" value="$(arg tag_db)"/>
    <param name="pose_file" value="$(arg pose_file)"/>
    <param name="odom_frame_id" value="odom"/>
    <param name="base_frame_id" value="base_link"/>
    <param name="global_frame_id" value="map"/>
    <param name="odom_model_type" value="diff"/>
    <param name="transform_tolerance" value="0.1"/>
    <!-- Raw images by default; "compressed" reads /camera/image_raw/compressed. -->
    <param name="image_transport" value="raw"/>
  </node>
</launch>
