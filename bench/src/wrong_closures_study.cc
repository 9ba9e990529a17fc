// bench/wrong-closures' mapper: `twintag map` with confident wrong closures
// offered to the pose graph (wrong_closures.h).
// Usage: wrong_closures_study DATASET OUT_MAP COUNT OFFSET_M [SEED]
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "twintag/common/dataset.h"
#include "twintag/mapping/map_builder.h"
#include "twintag/mapping/map_export.h"
#include "wrong_closures.h"

int main(int argc, char** argv) {
  if (argc < 5 || argc > 6) {
    std::fprintf(stderr, "usage: wrong_closures_study DATASET OUT_MAP COUNT OFFSET_M [SEED]\n");
    return 2;
  }
  try {
    const twintag::Dataset dataset = twintag::Dataset::Load(argv[1]);
    const twintag::mapping::MapBuilderOptions options;
    twintag::bench::WrongClosureOptions wrong;
    wrong.count = std::stoi(argv[3]);
    wrong.offset_m = std::stod(argv[4]);
    if (argc == 6) wrong.seed = std::stoull(argv[5]);
    twintag::bench::WrongClosures injector(wrong, options);
    const twintag::mapping::MapBuildResult result =
        twintag::mapping::BuildMapInjecting(dataset, options, {}, &injector);
    twintag::mapping::MapExportOptions export_options;
    export_options.overwrite = true;
    twintag::mapping::WriteMapFolder(argv[2], dataset, result, export_options);
    const twintag::mapping::MapBuildSummary& s = result.summary;
    std::printf("injected %d rejected %d loops_found %d loops_rejected %d\n", s.injected, s.injected_rejected,
                s.loops_found, s.loops_rejected);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wrong_closures_study: %s\n", e.what());
    return 1;
  }
}
