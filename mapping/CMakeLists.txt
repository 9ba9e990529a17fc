# twintag_mapping: occupancy grids, the map folder, scan matching, the pose graph
# with loop closure and the OctoMap / nav2 export (PCL/OctoMap/Ceres stay PRIVATE).
twintag_add_library(twintag_mapping
  SRCS
    src/occupancy_grid.cc
    src/map_io.cc
    src/carmen_import.cc
    src/scan_preprocessing.cc
    src/probability_grid.cc
    src/occupancy_integration.cc
    src/correlative_scan_matcher.cc
    src/ceres_scan_matcher.cc
    src/fast_correlative_matcher.cc
    src/pose_graph.cc
    src/odometry_scale.cc
    src/local_slam.cc
    src/piece_join_search.cc
    src/ray_contradiction.cc
    src/recording_breaks.cc
    src/loop_closure_search.cc
    src/pose_graph_backend.cc
    src/map_builder.cc
    src/map_builder_options.cc
    src/map_export.cc
  PUBLIC_LINK twintag::common
  PRIVATE_LINK ZLIB::ZLIB pcl_common pcl_filters Ceres::ceres ${OCTOMAP_LIBRARIES}
               opencv_core opencv_imgproc opencv_imgcodecs)
target_include_directories(twintag_mapping SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})

# twintag_mapping_studies: robustness studies of the map builder through its
# private constraint seam (mapping/src/constraint_injector.h): confident wrong
# loop closures. bench/wrong-closures and the map builder's tests link it;
# the twintag executable does not.
add_library(twintag_mapping_studies STATIC studies/wrong_closures.cc)
target_include_directories(twintag_mapping_studies PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/studies
                                                          ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(twintag_mapping_studies PUBLIC twintag_mapping PRIVATE twintag_warnings)
