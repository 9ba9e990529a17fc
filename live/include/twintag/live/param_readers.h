#pragma once
// The readers of the parameter table (param_table.h): a nav2 parameter file
// (for `twintag localize --params`, ROS 1's ~params_file and ROS 2's
// --params-file), ROS 2's `-p name:=value` overrides, and ROS 1's `~`
// parameters once the node has fetched them. Each takes the table it reads
// by, so a key added there is read everywhere. Unknown keys are errors naming
// the key (and the file and line).

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "twintag/live/node_params.h"
#include "twintag/live/param_table.h"

namespace twintag::live {

// What the readers met that has no effect.
struct ParamsReport {
  std::vector<std::string> ignored;    // Keys accepted and ignored (kIgnored), as given.
  std::vector<std::string> node_keys;  // The node's keys (kNode) given: no meaning to an offline run.

  void Merge(const ParamsReport& other);
};

// A node's name matched against a parameter file's top-level keys as rcl
// does: `amcl`, `/amcl`, `/ns/amcl`, with `*` for one name and `/**` for any
// namespace.
bool NodeNameMatches(const std::string& pattern, const std::string& node_fqn);

// A nav2 file: `NODE: {ros__parameters: {...}}` blocks (those of other nodes
// are skipped; none for this node is an error) or a flat map of the keys.
// Nested maps are dotted keys (`twintag: {lost_fit: ..}` is twintag.lost_fit).
// Reads over *params; throws InputError naming the file, line and key.
ParamsReport ReadParamsFile(const std::string& path, const std::string& node_fqn, NodeParams* params,
                            const ParamTable& table = NodeParamTable());

// The nav2 file as `twintag localize --params` takes it: its filter keys
// over the defaults, checked. `report` (optional) gets the keys it ignored.
localization::AmclParams ReadAmclParamsFile(const std::string& path, ParamsReport* report = nullptr,
                                            const ParamTable& table = NodeParamTable());

// ROS 2's `-p name:=value`, in order, over *params. Throws InputError naming
// `-p name`.
ParamsReport ApplyParamOverrides(const std::vector<std::pair<std::string, std::string>>& overrides,
                                 NodeParams* params, const ParamTable& table = NodeParamTable());

// ROS 1's private parameters by their top-level name (a struct's members
// belong to it), as the node fetched them from the master. `ns` names them
// in errors (`/amcl/`). ~params_file is read first (ReadParamsFile), then
// every other key over it. Throws InputError naming `ns` + key.
ParamsReport ApplyRos1Params(const std::map<std::string, ParamValue>& values, const std::string& ns,
                             NodeParams* params, const ParamTable& table = NodeParamTable());

}  // namespace twintag::live
