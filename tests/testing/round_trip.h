#pragma once
// A small simulated recording for bag round trips (scans, odometry, rendered
// images, ground truth: a few seconds in a room with a tag pair in view), and
// the check that a dataset came back as it went out.

#include <string>

namespace twintag::testing {

// Simulates the recording into `out` (a dataset folder); fails the test on error.
void SimulateRoundTripRecording(const std::string& work_dir, const std::string& out);

// scans.csv and odom.csv byte for byte, the geometry, mounts and intrinsics,
// the ground truth pose for pose, every image pixel for pixel.
void ExpectSameDataset(const std::string& original_dir, const std::string& copy_dir);

}  // namespace twintag::testing
