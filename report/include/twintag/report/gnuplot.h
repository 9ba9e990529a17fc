#pragma once
// Charts drawn by gnuplot (Debian's gnuplot-nox): a plot is described as
// data, written with its script to a scratch folder, rendered to PNG and SVG
// by the gnuplot program, and moved into place only when gnuplot succeeded.

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace twintag::report {

enum class PlotStyle { kLines, kPoints, kLinesPoints, kSteps, kBars };

struct PlotSeries {
  std::string title;
  std::vector<double> x;
  std::vector<double> y;
  std::vector<double> y_error;  // Optional error bars (same length as y).
  PlotStyle style = PlotStyle::kLines;
  std::string color;  // "#rrggbb"; empty = gnuplot's own.
};

// A shaded interval of x behind the data (the state timeline).
struct PlotBand {
  double x_from = 0.0;
  double x_to = 0.0;
  std::string color;
};

struct PlotSpec {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<PlotSeries> series;
  std::vector<PlotBand> bands;
  // Category names for the x axis (bar charts and path points): tick i at x = i.
  std::vector<std::string> x_categories;
  bool log_y = false;
  std::optional<std::pair<double, double>> y_range;
  int width_px = 900;
  int height_px = 340;

  std::string Check() const;  // Empty if valid.
};

// Renders to png_path and, unless empty, svg_path. Throws JobError naming the
// plot when gnuplot is missing or fails (with its message).
void RenderPlot(const PlotSpec& spec, const std::string& png_path, const std::string& svg_path);

// "gnuplot 5.4 patchlevel 4", or empty when gnuplot is not installed.
std::string GnuplotVersion();

}  // namespace twintag::report
