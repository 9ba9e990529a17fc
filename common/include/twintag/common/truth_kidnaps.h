#pragma once
// A simulated dataset's truth/kidnaps.csv (docs/formats.md): when the robot
// was picked up and put down. Written by the simulator, read for scoring.

#include <string>
#include <vector>

namespace twintag {

struct KidnapInterval {
  double t_start = 0.0;
  double t_end = 0.0;
};

// Throws InputError naming the file and line (columns t_start,t_end).
std::vector<KidnapInterval> ReadKidnaps(const std::string& path);
// Atomically.
void WriteKidnaps(const std::string& path, const std::vector<KidnapInterval>& kidnaps);

}  // namespace twintag
