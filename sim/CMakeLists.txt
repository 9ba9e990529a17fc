# twintag_sim: the world simulator (LiDAR, odometry, camera with rendered
# AprilTags) that writes datasets with their truth. Above mapping and tagdb,
# because it writes their formats for the truth map and the truth tags.
twintag_add_library(twintag_sim
  SRCS
    src/world.cc
    src/trajectory_generator.cc
    src/odometry_model.cc
    src/lidar_simulator.cc
    src/scene.cc
    src/camera_renderer.cc
    src/truth_map.cc
    src/simulator.cc
  PUBLIC_LINK twintag::common twintag::mapping twintag::tagdb
  PRIVATE_LINK opencv_core opencv_imgproc opencv_imgcodecs Threads::Threads)
target_include_directories(twintag_sim SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
