#include "twintag/common/config.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>
#include <set>

namespace twintag {

struct ConfigNode::State {
  YAML::Node node;
  std::string file;
  std::string path;
  std::set<std::string> used;
};

namespace {

std::string JoinPath(const std::string& parent, const std::string& key) {
  if (parent.empty() || key.empty()) return parent.empty() ? key : parent;
  if (!key.empty() && key[0] == '[') return parent + key;
  return parent + "." + key;
}

int LineOf(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? mark.line + 1 : 0;
}

}  // namespace

ConfigNode::ConfigNode(std::shared_ptr<State> state) : state_(std::move(state)) {}

ConfigNode ConfigNode::LoadFile(const std::string& path) {
  auto state = std::make_shared<State>();
  state->file = path;
  try {
    state->node = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InputError({path, 0, ""}, "cannot open file");
  } catch (const YAML::Exception& e) {
    throw InputError({path, e.mark.line >= 0 ? e.mark.line + 1 : 0, ""}, "invalid YAML: " + e.msg);
  }
  if (!state->node.IsMap()) throw InputError({path, 0, ""}, "expected a YAML mapping at the top level");
  return ConfigNode(state);
}

ConfigNode ConfigNode::LoadString(const std::string& text, const std::string& source_name) {
  auto state = std::make_shared<State>();
  state->file = source_name;
  try {
    state->node = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError({source_name, e.mark.line >= 0 ? e.mark.line + 1 : 0, ""}, "invalid YAML: " + e.msg);
  }
  if (!state->node.IsMap()) {
    throw InputError({source_name, 0, ""}, "expected a YAML mapping at the top level");
  }
  return ConfigNode(state);
}

namespace {
YAML::Node MergeNodes(const YAML::Node& base, const YAML::Node& overrides) {
  if (!base.IsMap() || !overrides.IsMap()) return overrides;
  YAML::Node merged(YAML::NodeType::Map);
  for (const auto& kv : base) merged[kv.first.Scalar()] = kv.second;
  for (const auto& kv : overrides) {
    const std::string key = kv.first.Scalar();
    if (base[key]) {
      merged[key] = MergeNodes(base[key], kv.second);
    } else {
      merged[key] = kv.second;
    }
  }
  return merged;
}
}  // namespace

ConfigNode ConfigNode::Merge(const ConfigNode& base, const ConfigNode& overrides) {
  auto state = std::make_shared<State>();
  state->file = base.file();
  state->path = base.path();
  state->node = MergeNodes(base.state_->node, overrides.state_->node);
  return ConfigNode(state);
}

bool ConfigNode::IsMap() const { return state_->node.IsMap(); }
bool ConfigNode::IsSequence() const { return state_->node.IsSequence(); }
bool ConfigNode::IsScalar() const { return state_->node.IsScalar(); }

bool ConfigNode::Has(const std::string& key) const {
  if (!state_->node.IsMap()) return false;
  const YAML::Node child = state_->node[key];
  return child.IsDefined() && !child.IsNull();
}

bool ConfigNode::HasMap(const std::string& key) const {
  if (!state_->node.IsMap()) return false;
  return state_->node[key].IsMap();
}

std::vector<std::string> ConfigNode::Keys() const {
  std::vector<std::string> keys;
  if (!state_->node.IsMap()) return keys;
  for (const auto& kv : state_->node) keys.push_back(kv.first.Scalar());
  return keys;
}

YAML::Node ConfigNode::Lookup(const std::string& key) const {
  if (!state_->node.IsMap()) Fail("", "expected a mapping");
  state_->used.insert(key);
  const YAML::Node child = state_->node[key];
  if (!child.IsDefined() || child.IsNull()) Fail(key, "required key is missing");
  return child;
}

ConfigNode ConfigNode::Make(const YAML::Node& node, const std::string& key) const {
  auto state = std::make_shared<State>();
  state->node = node;
  state->file = state_->file;
  state->path = JoinPath(state_->path, key);
  return ConfigNode(state);
}

namespace {

double ScalarToDouble(const ConfigNode& where, const YAML::Node& node, const std::string& key) {
  if (!node.IsScalar()) where.Fail(key, "expected a number");
  const std::string& text = node.Scalar();
  size_t consumed = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &consumed);
  } catch (const std::exception&) {
    consumed = 0;
  }
  if (consumed == 0 || consumed != text.size()) where.Fail(key, "expected a number, got '" + text + "'");
  if (!std::isfinite(value)) where.Fail(key, "expected a finite number, got '" + text + "'");
  return value;
}

int ScalarToInt(const ConfigNode& where, const YAML::Node& node, const std::string& key) {
  if (!node.IsScalar()) where.Fail(key, "expected an integer");
  const std::string& text = node.Scalar();
  size_t consumed = 0;
  long value = 0;
  try {
    value = std::stol(text, &consumed);
  } catch (const std::exception&) {
    consumed = 0;
  }
  if (consumed == 0 || consumed != text.size() || value < std::numeric_limits<int>::min() ||
      value > std::numeric_limits<int>::max()) {
    where.Fail(key, "expected an integer, got '" + text + "'");
  }
  return static_cast<int>(value);
}

}  // namespace

double ConfigNode::GetDouble(const std::string& key) const {
  const YAML::Node child = Lookup(key);
  return ScalarToDouble(Make(child, key), child, "");
}

int ConfigNode::GetInt(const std::string& key) const {
  const YAML::Node child = Lookup(key);
  return ScalarToInt(Make(child, key), child, "");
}

std::string ConfigNode::GetString(const std::string& key) const {
  const YAML::Node child = Lookup(key);
  if (!child.IsScalar()) Fail(key, "expected a string");
  return child.Scalar();
}

bool ConfigNode::GetBool(const std::string& key) const {
  const YAML::Node child = Lookup(key);
  if (!child.IsScalar()) Fail(key, "expected true or false");
  const std::string& text = child.Scalar();
  if (text == "true" || text == "True" || text == "TRUE") return true;
  if (text == "false" || text == "False" || text == "FALSE") return false;
  Fail(key, "expected true or false, got '" + text + "'");
}

double ConfigNode::GetDouble(const std::string& key, double fallback) const {
  if (!Has(key)) {
    state_->used.insert(key);
    return fallback;
  }
  return GetDouble(key);
}

int ConfigNode::GetInt(const std::string& key, int fallback) const {
  if (!Has(key)) {
    state_->used.insert(key);
    return fallback;
  }
  return GetInt(key);
}

std::string ConfigNode::GetString(const std::string& key, const std::string& fallback) const {
  if (!Has(key)) {
    state_->used.insert(key);
    return fallback;
  }
  return GetString(key);
}

bool ConfigNode::GetBool(const std::string& key, bool fallback) const {
  if (!Has(key)) {
    state_->used.insert(key);
    return fallback;
  }
  return GetBool(key);
}

std::vector<double> ConfigNode::GetDoubles(const std::string& key, size_t expected_size) const {
  return Make(Lookup(key), key).AsDoubles(expected_size);
}

std::vector<int> ConfigNode::GetInts(const std::string& key, size_t expected_size) const {
  const YAML::Node child = Lookup(key);
  const ConfigNode list = Make(child, key);
  if (!child.IsSequence()) list.Fail("", "expected a list of integers");
  if (expected_size != 0 && child.size() != expected_size) {
    list.Fail("",
              "expected " + std::to_string(expected_size) + " integers, got " + std::to_string(child.size()));
  }
  std::vector<int> out;
  for (size_t i = 0; i < child.size(); ++i) {
    out.push_back(ScalarToInt(list, child[i], "[" + std::to_string(i) + "]"));
  }
  return out;
}

ConfigNode ConfigNode::Child(const std::string& key) const {
  const YAML::Node child = Lookup(key);
  if (!child.IsMap()) Fail(key, "expected a mapping");
  return Make(child, key);
}

std::optional<ConfigNode> ConfigNode::OptionalChild(const std::string& key) const {
  if (!Has(key)) {
    state_->used.insert(key);
    return std::nullopt;
  }
  return Child(key);
}

std::vector<ConfigNode> ConfigNode::Sequence(const std::string& key) const {
  const YAML::Node child = Lookup(key);
  if (!child.IsSequence()) Fail(key, "expected a list");
  std::vector<ConfigNode> out;
  const ConfigNode list = Make(child, key);
  for (size_t i = 0; i < child.size(); ++i) out.push_back(list.Make(child[i], "[" + std::to_string(i) + "]"));
  return out;
}

double ConfigNode::AsDouble() const { return ScalarToDouble(*this, state_->node, ""); }
int ConfigNode::AsInt() const { return ScalarToInt(*this, state_->node, ""); }

std::vector<double> ConfigNode::AsDoubles(size_t expected_size) const {
  const YAML::Node& node = state_->node;
  if (!node.IsSequence()) Fail("", "expected a list of numbers");
  if (expected_size != 0 && node.size() != expected_size) {
    Fail("", "expected " + std::to_string(expected_size) + " numbers, got " + std::to_string(node.size()));
  }
  std::vector<double> out;
  for (size_t i = 0; i < node.size(); ++i) {
    out.push_back(ScalarToDouble(*this, node[i], "[" + std::to_string(i) + "]"));
  }
  return out;
}

void ConfigNode::MarkUsed(const std::string& key) const { state_->used.insert(key); }

void ConfigNode::CheckAllKeysUsed() const {
  if (!state_->node.IsMap()) return;
  for (const auto& kv : state_->node) {
    const std::string key = kv.first.Scalar();
    if (state_->used.count(key) == 0) {
      throw InputError({state_->file, LineOf(kv.first), JoinPath(state_->path, key)}, "unknown key");
    }
  }
}

const std::string& ConfigNode::file() const { return state_->file; }
const std::string& ConfigNode::path() const { return state_->path; }
int ConfigNode::line() const { return LineOf(state_->node); }

InputLocation ConfigNode::Location(const std::string& key) const {
  int line = LineOf(state_->node);
  if (!key.empty() && key[0] != '[' && state_->node.IsMap()) {
    for (const auto& kv : state_->node) {
      if (kv.first.Scalar() == key) line = LineOf(kv.first);
    }
  } else if (!key.empty() && key[0] == '[' && state_->node.IsSequence()) {
    const size_t index = std::stoul(key.substr(1));
    if (index < state_->node.size()) line = LineOf(state_->node[index]);
  }
  return {state_->file, line, JoinPath(state_->path, key)};
}

void ConfigNode::Fail(const std::string& key, const std::string& message) const {
  throw InputError(Location(key), message);
}

}  // namespace twintag
