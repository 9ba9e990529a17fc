#include <CLI/CLI.hpp>
#include <cstdio>

#include "commands.h"
#include "twintag/common/atomic_output.h"
#include "twintag/live/param_docs.h"
#include "twintag/live/param_table.h"

namespace twintag::apps {
namespace {

std::string TextListing() {
  std::string out;
  char line[512];
  for (const live::ParamSpec& spec : live::NodeParamTable()) {
    std::snprintf(line, sizeof(line), "%-34s %-8s %-7s %-22s %s\n", spec.Nav2Key().c_str(),
                  live::ParamSectionName(spec.section), live::ParamTypeName(spec.access.type),
                  live::DefaultText(spec).c_str(), spec.meaning);
    out += line;
  }
  return out;
}

}  // namespace

int RunParams(int argc, char** argv) {
  CLI::App app{
      "Every parameter of the localizer and the nodes: a listing, the nav2 amcl.yaml with every "
      "default (data/params/amcl.yaml), or the reference page (docs/parameters.md)",
      "twintag params"};
  std::string format = "text";
  std::string out_path;
  app.add_option("--format", format, "text (default) | yaml | markdown")
      ->check(CLI::IsMember({"text", "yaml", "markdown"}));
  app.add_option("--out", out_path, "file to write (default: standard output)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  return GuardedRun("params", [&]() {
    const std::string text = format == "yaml"       ? live::Nav2ParamsYaml()
                             : format == "markdown" ? live::ParamsMarkdown()
                                                    : TextListing();
    if (out_path.empty()) {
      std::fputs(text.c_str(), stdout);
    } else {
      WriteStringAtomically(out_path, text);
    }
    return kExitOk;
  });
}

}  // namespace twintag::apps
