find_package(GTest REQUIRED)
include(GoogleTest)

# twintag_add_test(NAME SRCS ... LINK ...): one gtest binary per module.
function(twintag_add_test name)
  cmake_parse_arguments(ARG "" "" "SRCS;LINK" ${ARGN})
  add_executable(${name} ${ARG_SRCS})
  target_link_libraries(${name} PRIVATE ${ARG_LINK} twintag_testing GTest::gtest twintag_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

add_library(twintag_testing STATIC testing/test_main.cc testing/temp_dir.cc)
target_include_directories(twintag_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(twintag_testing PUBLIC GTest::gtest twintag::common PRIVATE twintag_warnings)
# Defaults for the locations; the environment (same names) overrides them.
target_compile_definitions(twintag_testing PRIVATE
  TWINTAG_DEFAULT_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  TWINTAG_DEFAULT_BINARY="$<TARGET_FILE:twintag>")

twintag_add_test(common_test
  SRCS common/pose2_test.cc common/config_test.cc common/csv_test.cc common/dataset_test.cc
       common/camera_model_test.cc common/atomic_output_test.cc common/image_times_test.cc
  LINK twintag::common)

twintag_add_test(sim_test
  SRCS sim/world_test.cc sim/trajectory_test.cc sim/odometry_test.cc sim/lidar_test.cc
       sim/tag_rendering_test.cc sim/simulator_test.cc
  LINK twintag::sim twintag::tagdb)

# The wrong-closure study reaches the map builder through its private seam (mapping/studies).
twintag_add_test(mapping_e2e_test
  SRCS mapping/map_builder_test.cc
  LINK twintag::mapping twintag_mapping_studies twintag::evaluation twintag::sim)

twintag_add_test(mapping_test
  SRCS mapping/map_io_test.cc mapping/carmen_import_test.cc mapping/scan_matching_test.cc
       mapping/pose_graph_test.cc mapping/free_space_test.cc mapping/recording_breaks_test.cc
       mapping/pose_graph_backend_test.cc mapping/odometry_scale_test.cc mapping/ray_contradiction_test.cc
       mapping/loop_closure_search_test.cc
  LINK twintag::mapping twintag::evaluation twintag_test_fixtures ZLIB::ZLIB)
# The break detector and the back end are the map builder's own (not public): tested from its source folder.
target_include_directories(mapping_test PRIVATE ${PROJECT_SOURCE_DIR}/mapping/src)

twintag_add_test(evaluation_test
  SRCS evaluation/relations_test.cc evaluation/run_scoring_test.cc evaluation/scan_alignment_test.cc
       evaluation/tag_layout_test.cc
  LINK twintag::evaluation)

twintag_add_test(tagdb_test
  SRCS tagdb/tag_database_test.cc tagdb/detector_test.cc tagdb/corner_refinement_test.cc
       tagdb/template_fit_test.cc tagdb/apriltag_ros_export_test.cc tagdb/gray_image_test.cc
  LINK twintag::tagdb opencv_core opencv_imgproc opencv_imgcodecs Ceres::ceres yaml-cpp)

# Small worlds for unit tests: a tiny room, scans and tag views synthesised
# in it, SE(2) / SE(3) matchers.
add_library(twintag_test_fixtures STATIC testing/fixtures.cc)
target_include_directories(twintag_test_fixtures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(twintag_test_fixtures PUBLIC twintag::localization GTest::gtest PRIVATE twintag_warnings)

twintag_add_test(localization_test
  SRCS localization/tag_fix_test.cc localization/likelihood_field_test.cc localization/particle_test.cc
       localization/amcl_params_test.cc localization/localizer_test.cc localization/scan_refiner_test.cc
       localization/closeness_surface_test.cc localization/odometry_error_model_test.cc
       localization/filter_parts_test.cc localization/localizer_state_test.cc
  LINK twintag::localization twintag_test_fixtures Ceres::ceres)

# twintag_localizer against a real ROS master (roscore on 127.0.0.1, a free
# port, its own ROS_HOME): tests/ros_node/node_test.py under Debian's python3.
if(TARGET twintag_localizer)
  add_test(NAME ros_node_test
    COMMAND /usr/bin/python3 -W ignore ${CMAKE_CURRENT_SOURCE_DIR}/ros_node/node_test.py)
  set_tests_properties(ros_node_test PROPERTIES
    TIMEOUT 900
    # The longest test (about 6 minutes, mostly real-time playback): started
    # first, so a fresh checkout's ctest -j2 does not end on it alone.
    COST 1000
    SKIP_RETURN_CODE 77
    # Under the sanitizers: ROS 1's own allocations at exit are not ours to
    # report (live_test covers the node's logic with leak checks on).
    ENVIRONMENT "TWINTAG_BINARY=$<TARGET_FILE:twintag>;TWINTAG_NODE_BINARY=$<TARGET_FILE:twintag_localizer>;TWINTAG_SOURCE_DIR=${CMAKE_SOURCE_DIR};ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
endif()

twintag_add_test(live_test
  SRCS live/live_localizer_test.cc live/tag_worker_test.cc live/param_table_test.cc
  LINK twintag::live twintag_test_fixtures)

twintag_add_test(localization_e2e_test
  SRCS replay/localize_job_test.cc replay/run_folder_test.cc replay/hard_worlds_test.cc qa/validation_test.cc
       localization/measurement_model_test.cc ${PROJECT_SOURCE_DIR}/bench/src/tag_pair_views.cc
  LINK twintag::replay twintag::qa twintag::localization twintag::sim twintag::tagdb opencv_core opencv_imgcodecs)
# The tag model's rendered pair views live on the bench side (bench/tag-model).
target_include_directories(localization_e2e_test PRIVATE ${PROJECT_SOURCE_DIR}/bench/src)

twintag_add_test(survey_test
  SRCS tagdb/survey_test.cc
  LINK twintag::tagdb twintag::sim Ceres::ceres)

# Bag round trips share a small simulated recording and its check.
add_library(twintag_round_trip_testing STATIC testing/round_trip.cc)
target_link_libraries(twintag_round_trip_testing PUBLIC twintag_testing PRIVATE twintag::common GTest::gtest
                      opencv_core opencv_imgcodecs twintag_warnings)
target_include_directories(twintag_round_trip_testing SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

# ROS 2 messages, storage and bags: no ROS needed, built always.
twintag_add_test(rosmsg_test
  SRCS rosmsg/cdr_test.cc rosmsg/cdr_golden_test.cc rosmsg/type_support_test.cc rosmsg/scan_grid_test.cc
  LINK twintag::rosmsg)
twintag_add_test(rosbag2_test
  SRCS rosmsg/conversion_test.cc rosbag2/mcap_test.cc rosbag2/sqlite_test.cc rosbag2/ros2_bag_test.cc
       rosbag2/transform_tree_test.cc rosbag2/interop_test.cc
  LINK twintag::rosbag_io twintag::rosbag2 twintag::rosmsg twintag::mapping twintag::evaluation twintag::sim
       twintag_round_trip_testing nlohmann_json::nlohmann_json
       SQLite::SQLite3 opencv_core opencv_imgcodecs)
target_include_directories(rosbag2_test PRIVATE ${PROJECT_SOURCE_DIR}/rosbag_io/src ${PROJECT_SOURCE_DIR}/rosbag2/src)
add_dependencies(rosbag2_test twintag)

if(TWINTAG_WITH_ROS)
  twintag_add_test(rosbag_io_test
    SRCS rosbag_io/bag_import_test.cc rosbag_io/bag_export_test.cc rosbag_io/bag_fixture.cc
    LINK twintag::rosbag_io twintag::ros_msgs twintag_round_trip_testing twintag::mapping twintag::evaluation ROS1::bag opencv_core opencv_imgcodecs)
  # The message conversions are private to the module; their tests reach in.
  target_include_directories(rosbag_io_test PRIVATE ${PROJECT_SOURCE_DIR}/rosbag_io/src)
  add_dependencies(rosbag_io_test twintag)
endif()

twintag_add_test(e2e_test
  SRCS e2e/cli_test.cc
  LINK twintag::common twintag::mapping twintag::tagdb nlohmann_json::nlohmann_json)
add_dependencies(e2e_test twintag)

# Parser fuzz targets: replayed in the normal suite (saved inputs), and built
# as libFuzzer binaries with -DTWINTAG_BUILD_FUZZERS=ON (see bench/fuzz).
add_library(twintag_fuzz_targets STATIC fuzz/fuzz_targets.cc)
target_link_libraries(twintag_fuzz_targets PUBLIC twintag::sim twintag::report twintag::replay twintag::live twintag::qa twintag::evaluation twintag::localization twintag::calib twintag::mapping twintag::tagdb twintag::rosbag_io twintag::rosmsg twintag::common
                                           PRIVATE twintag_warnings)
if(TWINTAG_WITH_ROS)
  target_compile_definitions(twintag_fuzz_targets PRIVATE TWINTAG_WITH_ROS=1)
  set(twintag_ros_fuzz_targets rosbag)
endif()
twintag_add_test(fuzz_regressions_test
  SRCS fuzz/regressions_test.cc
  LINK twintag_fuzz_targets)

if(TWINTAG_BUILD_FUZZERS)
  foreach(target world dataset_yaml odom_csv scans_csv images_csv camera_yaml tagdb map carmen tum relations image_times aprilgrid mounting amcl_params pairs validate_options run_folder mcap sqlite cdr ${twintag_ros_fuzz_targets})
    add_executable(fuzz_${target} fuzz/fuzz_main.cc)
    target_compile_definitions(fuzz_${target} PRIVATE TWINTAG_FUZZ_TARGET="${target}")
    target_link_libraries(fuzz_${target} PRIVATE twintag_fuzz_targets)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

twintag_add_test(report_test
  SRCS report/report_test.cc report/chromium.cc report/gif_writer_test.cc
  LINK twintag::report twintag::replay twintag::localization twintag::sim)
# The GIF encoder is private to the module; its test reaches in.
target_include_directories(report_test PRIVATE ${PROJECT_SOURCE_DIR}/report/src)

twintag_add_test(experiments_test
  SRCS experiments/experiment_test.cc
  LINK twintag::experiments twintag::report)

twintag_add_test(calib_test
  SRCS calib/aprilgrid_test.cc calib/board_detector_test.cc calib/camera_calibration_test.cc
       calib/calib_cli_test.cc calib/hand_eye_test.cc calib/survey_on_rig_test.cc calib/grid_rendering.cc
  LINK twintag::calib twintag::tagdb opencv_core opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json)
target_include_directories(calib_test SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

# No function over 100 lines outside tests and benches (universal-ctags).
add_test(NAME function_lengths COMMAND ${PROJECT_SOURCE_DIR}/scripts/function-lengths.sh)
set_tests_properties(function_lengths PROPERTIES SKIP_RETURN_CODE 77)
