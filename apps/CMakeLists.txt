add_executable(twintag main.cc simulate_command.cc import_command.cc eval_command.cc map_command.cc localize_command.cc survey_command.cc validate_command.cc coverage_command.cc report_command.cc experiment_command.cc export_command.cc detect_command.cc calibrate_command.cc params_command.cc)
target_include_directories(twintag PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(twintag PRIVATE twintag::sim twintag::experiments twintag::report twintag::replay twintag::live twintag::qa twintag::evaluation twintag::localization twintag::calib twintag::tagdb twintag::mapping twintag::rosbag_io twintag::common CLI11::CLI11 nlohmann_json::nlohmann_json
                                      twintag_warnings)
target_compile_definitions(twintag PRIVATE TWINTAG_VERSION="${PROJECT_VERSION}")
if(TWINTAG_WITH_ROS)
  target_compile_definitions(twintag PRIVATE TWINTAG_WITH_ROS=1)
endif()
