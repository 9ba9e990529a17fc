# twintag_ceres_costs: header-only Ceres cost functors of the mapping front end
# (scan-to-grid refinement). Linked PRIVATE: Ceres stays out of
# every module's public headers.
add_library(twintag_ceres_costs INTERFACE)
add_library(twintag::ceres_costs ALIAS twintag_ceres_costs)
target_include_directories(twintag_ceres_costs INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(twintag_ceres_costs INTERFACE Ceres::ceres twintag::common)
