#include "twintag/live/param_readers.h"

#include <algorithm>

#include "twintag/common/config.h"
#include "twintag/common/errors.h"

namespace twintag::live {
namespace {

void AddOnce(std::vector<std::string>* list, const std::string& key) {
  if (std::find(list->begin(), list->end(), key) == list->end()) list->push_back(key);
}

void Note(const ParamSpec& spec, const std::string& key, ParamsReport* report) {
  if (spec.section == ParamSection::kIgnored) AddOnce(&report->ignored, key);
  if (spec.section == ParamSection::kNode) AddOnce(&report->node_keys, key);
}

std::vector<std::string> Split(const std::string& fqn) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (start <= fqn.size()) {
    const size_t end = std::min(fqn.find('/', start), fqn.size());
    if (end > start) parts.push_back(fqn.substr(start, end - start));
    start = end + 1;
  }
  return parts;
}

bool Matches(const std::vector<std::string>& pattern, size_t p, const std::vector<std::string>& name,
             size_t n) {
  if (p == pattern.size()) return n == name.size();
  if (pattern[p] == "**") {
    for (size_t k = n; k <= name.size(); ++k) {
      if (Matches(pattern, p + 1, name, k)) return true;
    }
    return false;
  }
  if (n == name.size()) return false;
  return (pattern[p] == "*" || pattern[p] == name[n]) && Matches(pattern, p + 1, name, n + 1);
}

// One scalar of the file, read as its entry's type (ConfigNode names the line).
void ReadScalar(const ConfigNode& node, const std::string& leaf, const ParamSpec& spec, NodeParams* params) {
  if (spec.access.set == nullptr) {
    node.MarkUsed(leaf);
    return;
  }
  ParamValue value;
  switch (spec.access.type) {
    case ParamType::kBool:
      value = node.GetBool(leaf);
      break;
    case ParamType::kInt:
      value = static_cast<int64_t>(node.GetInt(leaf));
      break;
    case ParamType::kDouble:
      value = node.GetDouble(leaf);
      break;
    case ParamType::kString:
      value = node.GetString(leaf);
      break;
  }
  if (const std::string why = SetParam(spec, value, params); !why.empty()) node.Fail(leaf, why);
}

// A map of parameters; nested maps are dotted keys.
void ReadMap(const ConfigNode& node, const std::string& prefix, const ParamTable& table, NodeParams* params,
             ParamsReport* report) {
  for (const std::string& leaf : node.Keys()) {
    const std::string key = prefix.empty() ? leaf : prefix + "." + leaf;
    const ParamSpec* spec = FindNav2Key(table, key);
    if (spec == nullptr && node.HasMap(leaf)) {
      ReadMap(node.Child(leaf), key, table, params, report);
      continue;
    }
    if (spec == nullptr)
      node.Fail(leaf, "unknown parameter '" + key + "' (docs/parameters.md lists every one)");
    Note(*spec, key, report);
    if (spec->section == ParamSection::kIgnored && node.HasMap(leaf)) {
      node.MarkUsed(leaf);
      continue;
    }
    ReadScalar(node, leaf, *spec, params);
  }
  node.CheckAllKeysUsed();
}

bool IsNodeBlock(const ConfigNode& root, const std::string& key) {
  return root.HasMap(key) && root.Child(key).Has("ros__parameters");
}

}  // namespace

void ParamsReport::Merge(const ParamsReport& other) {
  for (const std::string& key : other.ignored) AddOnce(&ignored, key);
  for (const std::string& key : other.node_keys) AddOnce(&node_keys, key);
}

bool NodeNameMatches(const std::string& pattern, const std::string& node_fqn) {
  // A relative pattern names the node in any namespace (rcl matches `amcl` against `/amcl` only; a
  // nav2 file's `amcl:` is meant for the node whatever its namespace).
  const std::vector<std::string> name = Split(node_fqn);
  std::vector<std::string> p = Split(pattern);
  if (pattern.empty() || pattern[0] != '/') p.insert(p.begin(), "**");
  return Matches(p, 0, name, 0);
}

ParamsReport ReadParamsFile(const std::string& path, const std::string& node_fqn, NodeParams* params,
                            const ParamTable& table) {
  const ConfigNode root = ConfigNode::LoadFile(path);
  ParamsReport report;
  const std::vector<std::string> keys = root.Keys();
  const bool nav2_layout =
      std::any_of(keys.begin(), keys.end(), [&](const std::string& k) { return IsNodeBlock(root, k); });
  if (!nav2_layout) {
    ReadMap(root, "", table, params, &report);
    return report;
  }
  bool found = false;
  for (const std::string& key : keys) {
    if (!IsNodeBlock(root, key))
      root.Fail(key, "expected NODE: {ros__parameters: {...}} like the other blocks");
    root.MarkUsed(key);
    if (!NodeNameMatches(key, node_fqn)) continue;  // Another node's.
    const ConfigNode block = root.Child(key);
    ReadMap(block.Child("ros__parameters"), "", table, params, &report);
    block.CheckAllKeysUsed();
    found = true;
  }
  if (!found) root.Fail("", "no ros__parameters block for the node " + node_fqn);
  return report;
}

localization::AmclParams ReadAmclParamsFile(const std::string& path, ParamsReport* report,
                                            const ParamTable& table) {
  NodeParams params;
  const ParamsReport read = ReadParamsFile(path, "/amcl", &params, table);
  if (const std::string why = params.amcl.Check(); !why.empty()) throw InputError({path, 0, ""}, why);
  if (report) *report = read;
  return params.amcl;
}

ParamsReport ApplyParamOverrides(const std::vector<std::pair<std::string, std::string>>& overrides,
                                 NodeParams* params, const ParamTable& table) {
  ParamsReport report;
  for (const auto& [key, text] : overrides) {
    const InputLocation where{"-p " + key, 0, ""};
    const ParamSpec* spec = FindNav2Key(table, key);
    if (spec == nullptr) throw InputError(where, "unknown parameter (docs/parameters.md lists every one)");
    Note(*spec, key, &report);
    ParamValue value;
    std::string why = ParseParamText(*spec, text, &value);
    if (why.empty()) why = SetParam(*spec, value, params);
    if (!why.empty()) throw InputError(where, why + " (given '" + text + "')");
  }
  return report;
}

ParamsReport ApplyRos1Params(const std::map<std::string, ParamValue>& values, const std::string& ns,
                             NodeParams* params, const ParamTable& table) {
  ParamsReport report;
  // Unknown keys first: a typo must not silently leave a default.
  for (const auto& [key, value] : values) {
    if (FindRos1Key(table, key) == nullptr)
      throw InputError({ns + key, 0, ""}, "unknown parameter (docs/parameters.md lists every one)");
  }
  const auto file = values.find("params_file");
  if (file != values.end() && TypeOf(file->second) == ParamType::kString &&
      !std::get<std::string>(file->second).empty()) {
    report.Merge(ReadParamsFile(std::get<std::string>(file->second), ns, params, table));
  }
  for (const auto& [key, value] : values) {
    const ParamSpec& spec = *FindRos1Key(table, key);
    Note(spec, key, &report);
    if (const std::string why = SetParam(spec, value, params); !why.empty())
      throw InputError({ns + key, 0, ""}, why);
  }
  return report;
}

}  // namespace twintag::live
