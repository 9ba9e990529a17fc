#pragma once
// The parameter table written out for people: the nav2 amcl.yaml with every
// default (data/params/amcl.yaml) and the reference page
// (docs/parameters.md). Tests compare the committed files with these, so a
// key added in the table cannot be missing from either.

#include <string>

#include "twintag/live/param_table.h"

namespace twintag::live {

std::string Nav2ParamsYaml(const ParamTable& table = NodeParamTable());
std::string ParamsMarkdown(const ParamTable& table = NodeParamTable());

}  // namespace twintag::live
