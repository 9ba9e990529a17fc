#pragma once
// Typed, strict access to a YAML document. Every key read is remembered, so
// CheckAllKeysUsed() can reject unknown or misspelled keys with their line
// (the Cartographer habit). Configs are parsed once, at the edge, into typed
// option structs; algorithms never see a ConfigNode.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "twintag/common/errors.h"

namespace YAML {
class Node;
}

namespace twintag {

class ConfigNode {
 public:
  // Throws InputError naming the file (and line for syntax errors).
  static ConfigNode LoadFile(const std::string& path);
  static ConfigNode LoadString(const std::string& text, const std::string& source_name);
  // Deep merge: maps are merged key by key, everything else is replaced.
  static ConfigNode Merge(const ConfigNode& base, const ConfigNode& overrides);

  bool IsMap() const;
  bool IsSequence() const;
  bool IsScalar() const;
  bool Has(const std::string& key) const;
  bool HasMap(const std::string& key) const;  // Present and a mapping.
  std::vector<std::string> Keys() const;

  // Required scalars (throw InputError if absent or of the wrong type).
  // Doubles must be finite.
  double GetDouble(const std::string& key) const;
  int GetInt(const std::string& key) const;
  std::string GetString(const std::string& key) const;
  bool GetBool(const std::string& key) const;
  // Optional scalars: the fallback when the key is absent.
  double GetDouble(const std::string& key, double fallback) const;
  int GetInt(const std::string& key, int fallback) const;
  std::string GetString(const std::string& key, const std::string& fallback) const;
  bool GetBool(const std::string& key, bool fallback) const;
  // A flow or block list of finite numbers; expected_size 0 accepts any size.
  std::vector<double> GetDoubles(const std::string& key, size_t expected_size = 0) const;
  std::vector<int> GetInts(const std::string& key, size_t expected_size = 0) const;

  ConfigNode Child(const std::string& key) const;  // Required map.
  std::optional<ConfigNode> OptionalChild(const std::string& key) const;
  std::vector<ConfigNode> Sequence(const std::string& key) const;  // Required list.

  // For list elements that are themselves scalars or lists.
  double AsDouble() const;
  int AsInt() const;
  std::vector<double> AsDoubles(size_t expected_size = 0) const;

  // Marks a key as known without reading it (e.g. handled elsewhere).
  void MarkUsed(const std::string& key) const;

  // Throws InputError for the first key of this map that was never read.
  // Not recursive: call it on every map node you parse.
  void CheckAllKeysUsed() const;

  const std::string& file() const;
  const std::string& path() const;  // "laser.base_from_laser", "" at the root.
  int line() const;                 // 1-based line of this node, 0 if unknown.
  InputLocation Location(const std::string& key = "") const;
  [[noreturn]] void Fail(const std::string& key, const std::string& message) const;

 private:
  struct State;
  explicit ConfigNode(std::shared_ptr<State> state);
  ConfigNode Make(const YAML::Node& node, const std::string& key) const;
  YAML::Node Lookup(const std::string& key) const;
  std::shared_ptr<State> state_;
};

}  // namespace twintag
