find_package(benchmark REQUIRED)
add_executable(localization_bench src/localization_bench.cc)
target_link_libraries(localization_bench PRIVATE twintag::localization twintag::sim benchmark::benchmark opencv_core
                                                 opencv_imgcodecs twintag_warnings)
target_include_directories(localization_bench SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(localization_bench PRIVATE TWINTAG_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

if(TWINTAG_WITH_ROS)
  add_executable(make_bag src/make_bag.cc)
  target_link_libraries(make_bag PRIVATE ROS1::bag opencv_core opencv_imgproc opencv_imgcodecs twintag_warnings)
  target_include_directories(make_bag SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
endif()

# twintag's aprilgrid corners against OpenCV's aruco ones (opencv_contrib).
find_package(OpenCV 4 QUIET COMPONENTS aruco)
if(TARGET opencv_aruco)
  add_executable(calibration_bench src/calibration_bench.cc)
  target_link_libraries(calibration_bench PRIVATE twintag::calib opencv_core opencv_imgcodecs opencv_calib3d opencv_aruco
                                                  twintag_warnings)
  target_include_directories(calibration_bench SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
endif()

# bench/wrong-closures: the map builder with confident wrong closures offered
# through its private constraint seam (mapping/studies).
add_executable(wrong_closures_study src/wrong_closures_study.cc)
target_link_libraries(wrong_closures_study PRIVATE twintag_mapping_studies twintag_warnings)

# bench/tag-model: the tag measurement model against rendered views of a tag
# pair (the views are shared with tests/localization/measurement_model_test).
add_executable(tag_model_study src/tag_model_study.cc src/tag_pair_views.cc)
target_link_libraries(tag_model_study PRIVATE twintag::localization twintag::sim twintag::tagdb twintag_warnings)
