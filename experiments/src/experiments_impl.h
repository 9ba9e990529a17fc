#pragma once

#include "twintag/experiments/experiment.h"

namespace twintag::experiments {

// factory and trap: classic global AMCL vs the dual-tag start-up. Writes into
// staging_dir (the experiment's folder before it is committed).
void RunStartupExperiment(const ExperimentOptions& options, const std::string& staging_dir,
                          ExperimentSummary* summary);
void RunDistanceExperiment(const ExperimentOptions& options, const std::string& staging_dir,
                           ExperimentSummary* summary);
void RunMultitagExperiment(const ExperimentOptions& options, const std::string& staging_dir,
                           ExperimentSummary* summary);

}  // namespace twintag::experiments
