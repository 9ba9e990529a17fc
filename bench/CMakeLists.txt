find_package(benchmark REQUIRED)
add_executable(localization_bench src/localization_bench.cc)
target_link_libraries(localization_bench PRIVATE twintag::localization twintag::sim benchmark::benchmark opencv_core
                                                 opencv_imgcodecs twintag_warnings)
target_include_directories(localization_bench SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(localization_bench PRIVATE TWINTAG_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
