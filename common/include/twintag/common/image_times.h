#pragma once
// When each image was taken, from an index file beside the images: a
// twintag dataset's images.csv (`t,file`, seconds) or a EuRoC / Kalibr
// data.csv (`#timestamp [ns],filename`, nanoseconds). Images are matched by
// their name without folder and extension (yac's data.csv lists .png names
// for its .jpg files).

#include <map>
#include <string>
#include <vector>

namespace twintag {

// Name stem -> time (s). Throws InputError naming the file, line and field:
// an unknown header, a bad number, an empty or repeated name.
std::map<std::string, double> ReadImageTimes(const std::string& path);

// The time of `image` (a path) in `times`; throws InputError naming the
// image and `times_path` when it is not listed.
double ImageTime(const std::map<std::string, double>& times, const std::string& times_path,
                 const std::string& image);

// EuRoC / Kalibr image names are their time stamp in nanoseconds
// (<timestamp_ns>.jpg); InputError naming the image otherwise.
double TimeFromImageName(const std::string& image);

// Every image's time: from `times_path` (ReadImageTimes) when given, else
// from its name.
std::vector<double> ImageTimesOf(const std::vector<std::string>& images, const std::string& times_path);

}  // namespace twintag
