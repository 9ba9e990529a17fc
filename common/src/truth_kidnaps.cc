#include "twintag/common/truth_kidnaps.h"

#include <cstdio>

#include "twintag/common/atomic_output.h"
#include "twintag/common/csv.h"

namespace twintag {

std::vector<KidnapInterval> ReadKidnaps(const std::string& path) {
  std::vector<KidnapInterval> out;
  CsvReader reader(path, {"t_start", "t_end"});
  while (reader.Next()) out.push_back({reader.Timestamp(0), reader.Double(1)});
  return out;
}

void WriteKidnaps(const std::string& path, const std::vector<KidnapInterval>& kidnaps) {
  WriteFileAtomically(path, [&](std::ostream& stream) {
    stream << "t_start,t_end\n";
    char buffer[64];
    for (const KidnapInterval& k : kidnaps) {
      std::snprintf(buffer, sizeof(buffer), "%.6f,%.6f\n", k.t_start, k.t_end);
      stream << buffer;
    }
  });
}

}  // namespace twintag
