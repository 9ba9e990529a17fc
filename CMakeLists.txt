cmake_minimum_required(VERSION 3.16)
project(twintag VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TWINTAG_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TWINTAG_BUILD_BENCHMARKS "Build the Google Benchmark programs" OFF)
option(TWINTAG_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

option(TWINTAG_BUILD_FUZZERS "Build libFuzzer targets (needs clang; implies TWINTAG_SANITIZE)" OFF)

if(TWINTAG_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TWINTAG_BUILD_FUZZERS needs clang: -DCMAKE_CXX_COMPILER=clang++")
  endif()
  set(TWINTAG_SANITIZE ON)
  # Coverage feedback for all of our code; the fuzzer main is linked per target.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

if(TWINTAG_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

# PCL's CMake config drags in VTK, which we never use.
set(CMAKE_DISABLE_FIND_PACKAGE_VTK ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
find_package(apriltag REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PCL 1.10 REQUIRED COMPONENTS common filters)
find_package(Ceres 2 REQUIRED)
find_package(octomap REQUIRED)
# ROS 2 bag storage: sqlite3, and MCAP's zstd and lz4 chunks.
find_package(SQLite3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET GLOBAL libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET GLOBAL liblz4)

# ROS 1 (Debian 12's ros_comm 1.15): bag import/export. On by default when
# the packages are installed; twintag builds and tests without them.
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
find_package(ROS1 QUIET)
option(TWINTAG_WITH_ROS "Build the ROS 1 bag import/export (needs Debian's ROS 1 packages)" ${ROS1_FOUND})
if(TWINTAG_WITH_ROS AND NOT ROS1_FOUND)
  find_package(ROS1 REQUIRED)  # Lists what is missing.
endif()
# The live node needs roscpp and friends on top of the bag libraries.
set(_node_default OFF)
if(TWINTAG_WITH_ROS AND ROS1_NODE_FOUND)
  set(_node_default ON)
endif()
option(TWINTAG_WITH_ROS_NODE "Build the twintag_localizer ROS 1 node (roscpp, tf2_ros, image_transport, cv_bridge)"
       ${_node_default})
if(TWINTAG_WITH_ROS_NODE AND NOT ROS1_NODE_FOUND)
  message(FATAL_ERROR "TWINTAG_WITH_ROS_NODE needs Debian's roscpp, tf2_ros, image_transport, cv_bridge, "
                      "diagnostic_updater, std_srvs, nav_msgs: scripts/install-deps.sh installs them")
endif()
message(STATUS "twintag: ROS 1 bags ${TWINTAG_WITH_ROS}, ROS 1 node ${TWINTAG_WITH_ROS_NODE}")

include(cmake/TwintagHelpers.cmake)

add_subdirectory(common)
add_subdirectory(mapping)
add_subdirectory(tagdb)
add_subdirectory(calib)
add_subdirectory(localization)
add_subdirectory(evaluation)
add_subdirectory(qa)
add_subdirectory(replay)
add_subdirectory(live)
add_subdirectory(sim)
add_subdirectory(report)
add_subdirectory(experiments)
add_subdirectory(rosmsg)
add_subdirectory(rosbag2)
if(TWINTAG_WITH_ROS)
  add_subdirectory(ros_msgs)
endif()
add_subdirectory(rosbag_io)  # ROS 2 bags always; ROS 1 bags with TWINTAG_WITH_ROS.
if(TWINTAG_WITH_ROS_NODE)
  add_subdirectory(ros_node)
endif()
add_subdirectory(apps)
if(TWINTAG_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(TWINTAG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
