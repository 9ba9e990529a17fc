#pragma once
// One entry point per parser, shared by the libFuzzer binaries (clang,
// -fsanitize=fuzzer) and by the regression test that replays every saved
// input in tests/fuzz/regressions/<target>/ in the normal suite.
//
// Each target feeds the bytes to a reader as a file. Bad input must surface as
// twintag::InputError; anything else (a crash, a sanitizer report, another
// exception) is a finding.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace twintag::fuzz {

using FuzzTarget = void (*)(const uint8_t* data, size_t size);

struct NamedTarget {
  const char* name;
  FuzzTarget run;
};

// All targets: world, dataset_yaml, odom_csv, scans_csv, images_csv,
// camera_yaml, tagdb, map, carmen, tum, relations, image_times, aprilgrid, mounting, amcl_params, pairs,
// validate_options, run_folder, and rosbag when built with ROS 1.
const std::vector<NamedTarget>& AllTargets();
FuzzTarget FindTarget(const std::string& name);

}  // namespace twintag::fuzz
