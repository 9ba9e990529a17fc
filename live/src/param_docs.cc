#include "twintag/live/param_docs.h"

#include <sstream>

namespace twintag::live {
namespace {

std::string Comment(const ParamSpec& spec) {
  std::string c = spec.meaning;
  if (*spec.unit) c += c.empty() ? std::string(spec.unit) : std::string(" (") + spec.unit + ")";
  return c;
}

// One key of the file; a default that is not a constant stays a comment.
void YamlLine(std::ostream& out, const ParamSpec& spec, const std::string& indent) {
  if (spec.default_note) {
    out << indent << "# " << spec.name << ": " << ParamValueText(spec.access.get(NodeParams()))
        << "  # default: " << spec.default_note;
    if (*spec.meaning) out << "; " << Comment(spec);
    out << "\n";
    return;
  }
  out << indent << spec.name << ": " << ParamValueText(spec.access.get(NodeParams()));
  if (const std::string c = Comment(spec); !c.empty()) out << "  # " << c;
  out << "\n";
}

bool InFile(const ParamSpec& spec, ParamSection section) {
  return spec.section == section && (spec.frontends & kNav2Style) && spec.access.get != nullptr;
}

std::string Code(const std::string& s) { return s.empty() ? "" : "`" + s + "`"; }

// A table cell: a `|` in it would end the cell.
std::string Cell(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

std::string Nav2ParamsYaml(const ParamTable& table) {
  std::ostringstream out;
  out << "# The localizer's parameters in nav2's amcl.yaml layout, each at its default\n"
         "# (written by `twintag params --yaml` from the one parameter table;\n"
         "# docs/parameters.md explains each). `twintag localize --params` and the\n"
         "# nodes read it; any nav2 amcl file is accepted as it is.\n"
         "amcl:\n  ros__parameters:\n";
  for (const ParamSpec& spec : table)
    if (InFile(spec, ParamSection::kFilter)) YamlLine(out, spec, "    ");
  out << "    twintag:\n";
  for (const ParamSpec& spec : table)
    if (InFile(spec, ParamSection::kTwintag)) YamlLine(out, spec, "      ");
  out << "    # The node's own (twintag_localizer; no meaning to `twintag localize`):\n";
  for (const ParamSpec& spec : table) {
    if (!InFile(spec, ParamSection::kNode)) continue;
    std::ostringstream line;
    YamlLine(line, spec, "");
    const std::string text = line.str();
    out << "    " << (text.rfind("# ", 0) == 0 ? "" : "# ") << text;
  }
  return out.str();
}

std::string ParamsMarkdown(const ParamTable& table) {
  std::ostringstream out;
  out << "# Parameters\n\n"
         "Every parameter of the localizer and of the nodes, from the one table in\n"
         "`live/src/param_table.cc` (this page is written by `twintag params --markdown`;\n"
         "a test fails when it is out of date). The same names are read from a nav2\n"
         "`amcl.yaml` (`twintag localize --params`, the nodes' parameter files), as\n"
         "ROS 2 parameters (`-p name:=value`; twintag's filter keys as `twintag.NAME`)\n"
         "and as ROS 1 `~` parameters (under ROS 1 amcl's name where it has one;\n"
         "twintag's keys flat: `~lost_fit`). An unknown key is an error naming it.\n"
         "`data/params/amcl.yaml` holds every default.\n";
  const struct {
    ParamSection section;
    const char* title;
  } sections[] = {
      {ParamSection::kFilter, "nav2 amcl's keys"},
      {ParamSection::kTwintag, "twintag's filter keys (under `twintag:` in a file)"},
      {ParamSection::kNode, "The node's keys (no meaning to `twintag localize`)"},
      {ParamSection::kIgnored, "Accepted and ignored"},
  };
  for (const auto& s : sections) {
    out << "\n## " << s.title << "\n\n";
    out << "| key | ROS 1 `~` | type | default | range | unit | meaning |\n|---|---|---|---|---|---|---|\n";
    for (const ParamSpec& spec : table) {
      if (spec.section != s.section) continue;
      const std::string nav2 = (spec.frontends & kNav2Style) ? Code(spec.Nav2Key()) : "-";
      const std::string ros1 = !(spec.frontends & kRos1) ? "-"
                               : spec.ros1_name          ? Code(spec.ros1_name)
                                                         : "same";
      out << "| " << nav2 << " | " << ros1 << " | " << ParamTypeName(spec.access.type) << " | "
          << Cell(DefaultText(spec)) << " | " << Cell(spec.range) << " | " << spec.unit << " | "
          << Cell(spec.meaning) << " |\n";
    }
  }
  return out.str();
}

}  // namespace twintag::live
