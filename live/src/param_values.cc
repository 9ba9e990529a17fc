#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "twintag/live/param_table.h"

namespace twintag::live {

const char* ParamTypeName(ParamType type) {
  switch (type) {
    case ParamType::kBool:
      return "bool";
    case ParamType::kInt:
      return "int";
    case ParamType::kDouble:
      return "double";
    case ParamType::kString:
      return "string";
  }
  return "?";
}

const char* ParamSectionName(ParamSection section) {
  switch (section) {
    case ParamSection::kFilter:
      return "filter";
    case ParamSection::kTwintag:
      return "twintag";
    case ParamSection::kNode:
      return "node";
    case ParamSection::kIgnored:
      return "ignored";
  }
  return "?";
}

std::string ParamValueText(const ParamValue& value) {
  switch (TypeOf(value)) {
    case ParamType::kBool:
      return std::get<bool>(value) ? "true" : "false";
    case ParamType::kInt:
      return std::to_string(std::get<int64_t>(value));
    case ParamType::kDouble: {
      // The shortest text that reads back as the same double, with a point
      // and without an exponent where a person would not write one.
      const double v = std::get<double>(value);
      const bool fixed = v == 0.0 || (std::abs(v) >= 1e-6 && std::abs(v) < 1e15);
      char text[64];
      for (int digits = 1; digits <= 17; ++digits) {
        std::snprintf(text, sizeof(text), fixed ? "%.*f" : "%.*g", digits, v);
        if (std::strtod(text, nullptr) == v) break;
      }
      std::string s = text;
      if (s.find_first_of(".en") == std::string::npos) s += ".0";
      return s;
    }
    case ParamType::kString:
      return "\"" + std::get<std::string>(value) + "\"";
  }
  return "";
}

std::string ParamSpec::Nav2Key() const {
  return section == ParamSection::kTwintag ? std::string("twintag.") + name : std::string(name);
}

const ParamSpec* FindNav2Key(const ParamTable& table, const std::string& key) {
  for (const ParamSpec& spec : table) {
    if (!(spec.frontends & kNav2Style)) continue;
    const std::string name = spec.Nav2Key();
    if (key == name) return &spec;
    // An ignored key may be a map (nav2's initial_pose: {x, y, z, yaw}).
    if (spec.section == ParamSection::kIgnored && key.rfind(name + ".", 0) == 0) return &spec;
  }
  return nullptr;
}

const ParamSpec* FindRos1Key(const ParamTable& table, const std::string& key) {
  for (const ParamSpec& spec : table) {
    if ((spec.frontends & kRos1) && key == spec.Ros1Key()) return &spec;
  }
  return nullptr;
}

std::string SetParam(const ParamSpec& spec, const ParamValue& value, NodeParams* params) {
  if (spec.access.set == nullptr) return "";  // Accepted and ignored, whatever it holds.
  const ParamType want = spec.access.type;
  ParamValue typed = value;
  if (want == ParamType::kDouble && TypeOf(value) == ParamType::kInt) {
    typed = static_cast<double>(std::get<int64_t>(value));
  } else if (want == ParamType::kInt && TypeOf(value) == ParamType::kDouble) {
    const double d = std::get<double>(value);
    if (!(d == std::floor(d) && std::abs(d) < 9e15)) return "expected an integer";
    typed = static_cast<int64_t>(d);
  } else if (TypeOf(value) != want) {
    return std::string("expected ") + (want == ParamType::kBool     ? "true or false"
                                       : want == ParamType::kString ? "a string"
                                                                    : "a number");
  }
  if (want == ParamType::kDouble && !std::isfinite(std::get<double>(typed))) return "must be finite";
  return spec.access.set(typed, params);
}

std::string ParseParamText(const ParamSpec& spec, const std::string& text, ParamValue* value) {
  // YAML 1.2 core schema's scalars, as rcl reads `-p name:=value`.
  if (text == "true" || text == "True" || text == "TRUE") {
    *value = true;
  } else if (text == "false" || text == "False" || text == "FALSE") {
    *value = false;
  } else {
    const char* begin = text.c_str();
    char* end = nullptr;
    errno = 0;
    const long long i = std::strtoll(begin, &end, 10);
    if (!text.empty() && *end == '\0' && errno == 0) {
      *value = static_cast<int64_t>(i);
    } else {
      errno = 0;
      const double d = std::strtod(begin, &end);
      const bool number =
          !text.empty() && *end == '\0' && errno == 0 && text.find_first_of("xXnN") == std::string::npos;
      if (number) {
        *value = d;
      } else {
        std::string s = text;
        if (s.size() >= 2 && (s.front() == '"' || s.front() == '\'') && s.back() == s.front())
          s = s.substr(1, s.size() - 2);
        *value = s;
      }
    }
  }
  // A string parameter takes the text as it is (a frame called "1").
  if (spec.access.type == ParamType::kString && TypeOf(*value) != ParamType::kString) {
    std::string s = text;
    *value = s;
  }
  return "";
}

std::string DefaultText(const ParamSpec& spec) {
  if (spec.default_note) return spec.default_note;
  if (spec.access.get == nullptr) return "";
  return ParamValueText(spec.access.get(NodeParams()));
}

}  // namespace twintag::live
