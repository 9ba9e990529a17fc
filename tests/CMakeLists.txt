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
       common/camera_model_test.cc common/atomic_output_test.cc
  LINK twintag::common)

twintag_add_test(sim_test
  SRCS sim/world_test.cc sim/trajectory_test.cc sim/odometry_test.cc sim/lidar_test.cc
       sim/tag_rendering_test.cc sim/simulator_test.cc
  LINK twintag::sim twintag::tagdb)

twintag_add_test(mapping_test
  SRCS mapping/map_io_test.cc mapping/carmen_import_test.cc mapping/relations_test.cc
  LINK twintag::mapping ZLIB::ZLIB)

twintag_add_test(tagdb_test
  SRCS tagdb/tag_database_test.cc tagdb/detector_test.cc
  LINK twintag::tagdb opencv_core opencv_imgcodecs)

twintag_add_test(e2e_test
  SRCS e2e/cli_test.cc
  LINK twintag::common twintag::mapping twintag::tagdb)
add_dependencies(e2e_test twintag)
