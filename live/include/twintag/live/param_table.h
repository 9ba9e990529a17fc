#pragma once
// The one table of the localizer's and the nodes' parameters: for each its
// name, type, default (read from a default NodeParams), range, unit, meaning,
// the names it answers to (nav2's amcl.yaml and ROS 2; ROS 1 amcl), or that it
// is accepted and ignored. The nav2 file reader, the ROS 1 and ROS 2 readers,
// data/params/amcl.yaml and docs/parameters.md all come from it
// (param_readers.h, param_docs.h).

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "twintag/live/node_params.h"

namespace twintag::live {

enum class ParamType { kBool, kInt, kDouble, kString };
const char* ParamTypeName(ParamType type);

// Index order is ParamType's.
using ParamValue = std::variant<bool, int64_t, double, std::string>;
inline ParamType TypeOf(const ParamValue& value) { return static_cast<ParamType>(value.index()); }
std::string ParamValueText(const ParamValue& value);  // YAML scalar: 0.25, true, "map".

enum class ParamSection {
  kFilter,   // nav2 amcl's own keys, at the top of ros__parameters.
  kTwintag,  // twintag's filter keys: under `twintag:` in a file, `twintag.NAME` in ROS 2, `~NAME` in ROS 1.
  kNode,     // The node's: frames, files, start-up; no meaning to `twintag localize`.
  kIgnored,  // amcl's or nav2's with no meaning here: accepted, reported, no effect.
};
const char* ParamSectionName(ParamSection section);

// Where a key is spelled: nav2-style names (a nav2 amcl.yaml, ROS 2
// parameters) and ROS 1 amcl's `~` names.
enum ParamFrontends : unsigned { kNav2Style = 1u, kRos1 = 2u, kBothFrontends = 3u };

struct ParamAccess {
  ParamType type;
  ParamValue (*get)(const NodeParams&);
  // The value has the entry's type; returns "" or why it is refused.
  std::string (*set)(const ParamValue&, NodeParams*);
};

struct ParamSpec {
  const char* name;  // nav2's (or twintag's) name.
  ParamSection section;
  const char* ros1_name;  // ROS 1 amcl's, when it differs; nullptr: the same.
  unsigned frontends;
  const char* unit;
  const char* range;
  const char* meaning;
  ParamAccess access;
  // Set when the default is not a constant (the dataset's drive, the map
  // folder's odometry.yaml); written commented out in amcl.yaml.
  const char* default_note = nullptr;

  // `twintag.lost_fit` for a kTwintag key, else the name.
  std::string Nav2Key() const;
  std::string Ros1Key() const { return ros1_name ? ros1_name : name; }
};

using ParamTable = std::vector<ParamSpec>;

// Every parameter, in the order the docs and amcl.yaml list them.
const ParamTable& NodeParamTable();

// The entry answering to `key` in that frontend (nav2-style: the dotted key),
// nullptr if none.
const ParamSpec* FindNav2Key(const ParamTable& table, const std::string& key);
const ParamSpec* FindRos1Key(const ParamTable& table, const std::string& key);

// Sets one parameter from a value of any type the entry can take (an integer
// for a double); returns "" or why not (the type, the range).
std::string SetParam(const ParamSpec& spec, const ParamValue& value, NodeParams* params);

// A command-line or ROS 2 `-p` value: YAML's scalars, read as the entry's
// type. Returns "" or why not.
std::string ParseParamText(const ParamSpec& spec, const std::string& text, ParamValue* value);

// What a default NodeParams holds, as text.
std::string DefaultText(const ParamSpec& spec);

}  // namespace twintag::live
