#include "twintag/experiments/experiment.h"

#include <algorithm>
#include <chrono>
#include <filesystem>

#include "experiments_impl.h"
#include "twintag/common/atomic_output.h"
#include "twintag/common/errors.h"

namespace twintag::experiments {

const std::vector<std::string>& ExperimentNames() {
  static const std::vector<std::string> names = {"factory", "trap", "distance", "multitag"};
  return names;
}

std::string ExperimentOptions::Check() const {
  const auto& names = ExperimentNames();
  if (std::find(names.begin(), names.end(), name) == names.end())
    return "unknown experiment '" + name + "' (factory, trap, distance, multitag)";
  if (out_dir.empty()) return "--out is required";
  if (seeds < 1 || seeds > 100) return "--seeds must be 1-100";
  if (threads < 0) return "--threads must be >= 0";
  if (inputs != "truth" && inputs != "pipeline")
    return "--inputs must be truth or pipeline, not '" + inputs + "'";
  return "";
}

ExperimentSummary RunExperiment(const ExperimentOptions& options) {
  if (const std::string problem = options.Check(); !problem.empty()) throw InputError({"", 0, ""}, problem);
  const auto start = std::chrono::steady_clock::now();
  ExperimentSummary summary;
  AtomicDirectory out(options.out_dir, options.overwrite);
  if (options.name == "distance") {
    RunDistanceExperiment(options, out.staging_path(), &summary);
  } else if (options.name == "multitag") {
    RunMultitagExperiment(options, out.staging_path(), &summary);
  } else {
    RunStartupExperiment(options, out.staging_path(), &summary);
  }
  out.Commit();
  summary.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace twintag::experiments
