#include "twintag/report/gnuplot.h"

#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "twintag/common/errors.h"

namespace twintag::report {

namespace fs = std::filesystem;

namespace {

// gnuplot single-quoted strings: only a quote itself needs care.
std::string Quote(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

std::string StyleOf(const PlotSeries& s) {
  std::string with;
  switch (s.style) {
    case PlotStyle::kLines:
      with = "lines lw 2";
      break;
    case PlotStyle::kPoints:
      with = "points pt 7 ps 0.6";
      break;
    case PlotStyle::kLinesPoints:
      with = "linespoints lw 2 pt 7 ps 0.9";
      break;
    case PlotStyle::kSteps:
      with = "steps lw 2";
      break;
    case PlotStyle::kBars:
      with = "boxes fs solid 0.7";
      break;
  }
  if (!s.y_error.empty())
    with = s.style == PlotStyle::kBars ? "boxerrorbars fs solid 0.7" : "yerrorlines lw 2 pt 7 ps 0.9";
  if (!s.color.empty()) with += " lc rgb " + Quote(s.color);
  return with;
}

// Runs a command, returning its exit status and what it printed.
int RunCommand(const std::string& command, std::string* output) {
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen((command + " 2>&1").c_str(), "r"), pclose);
  if (!pipe) return -1;
  std::array<char, 512> buffer{};
  while (fgets(buffer.data(), static_cast<int>(buffer.size()), pipe.get())) *output += buffer.data();
  const int status = pclose(pipe.release());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string ShellQuote(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

void WriteScript(const PlotSpec& spec, const fs::path& scratch, std::ostream& gp) {
  gp << "set title " << Quote(spec.title) << " noenhanced\n"
     << "set xlabel " << Quote(spec.x_label) << " noenhanced\n"
     << "set ylabel " << Quote(spec.y_label) << " noenhanced\n"
     << "set grid\nset key outside right top noenhanced\nset datafile missing 'nan'\n";
  if (spec.log_y) gp << "set logscale y\nset format y '%g'\n";
  const bool bars = std::any_of(spec.series.begin(), spec.series.end(),
                                [](const PlotSeries& s) { return s.style == PlotStyle::kBars; });
  if (spec.y_range) {
    gp << "set yrange [" << spec.y_range->first << ":" << spec.y_range->second << "]\n";
  } else if (bars && !spec.log_y) {
    gp << "set yrange [0:*]\n";  // A bar's length is its value: never cut off its base.
  }
  if (!spec.x_categories.empty()) {
    gp << "set xtics (";
    for (size_t i = 0; i < spec.x_categories.size(); ++i)
      gp << (i ? ", " : "") << Quote(spec.x_categories[i]) << " " << i;
    gp << ")\nset xrange [-0.6:" << static_cast<double>(spec.x_categories.size()) - 0.4 << "]\n";
    gp << "set boxwidth " << 0.8 / std::max<size_t>(1, spec.series.size()) << "\n";
  }
  int object = 1;
  for (const PlotBand& b : spec.bands) {
    gp << "set object " << object++ << " rect from " << b.x_from << ", graph 0 to " << b.x_to
       << ", graph 1 fc rgb " << Quote(b.color) << " fs solid 0.25 noborder behind\n";
  }
  gp << "plot ";
  for (size_t i = 0; i < spec.series.size(); ++i) {
    const PlotSeries& s = spec.series[i];
    const fs::path data = scratch / ("series" + std::to_string(i) + ".dat");
    std::ofstream out(data);
    out.precision(9);
    for (size_t k = 0; k < s.x.size(); ++k) {
      out << s.x[k] << ' ' << s.y[k];
      if (!s.y_error.empty()) out << ' ' << s.y_error[k];
      out << '\n';
    }
    if (!out) throw JobError("cannot write plot data in " + scratch.string());
    const char* using_columns = s.y_error.empty() ? "1:2" : "1:2:3";
    gp << (i ? ", \\\n     " : "") << Quote(data.string()) << " using " << using_columns << " with "
       << StyleOf(s) << " title " << Quote(s.title);
  }
  gp << "\n";
}

}  // namespace

std::string PlotSpec::Check() const {
  if (series.empty()) return "a plot needs at least one series";
  for (const PlotSeries& s : series) {
    if (s.x.size() != s.y.size()) return "series '" + s.title + "': x and y differ in length";
    if (!s.y_error.empty() && s.y_error.size() != s.y.size())
      return "series '" + s.title + "': y_error and y differ in length";
    if (s.x.empty()) return "series '" + s.title + "' is empty";
  }
  if (width_px < 100 || height_px < 100) return "plot size below 100 px";
  return "";
}

std::string GnuplotVersion() {
  std::string output;
  if (RunCommand("gnuplot --version", &output) != 0) return "";
  while (!output.empty() && (output.back() == '\n' || output.back() == '\r')) output.pop_back();
  return output;
}

void RenderPlot(const PlotSpec& spec, const std::string& png_path, const std::string& svg_path) {
  if (const std::string problem = spec.Check(); !problem.empty())
    throw JobError("plot '" + spec.title + "': " + problem);
  std::string scratch_template = (fs::temp_directory_path() / "twintag-plot-XXXXXX").string();
  if (!mkdtemp(scratch_template.data()))
    throw JobError("cannot make a scratch folder for plot " + spec.title);
  const fs::path scratch = scratch_template;
  struct Cleanup {
    fs::path dir;
    ~Cleanup() {
      std::error_code ignored;
      fs::remove_all(dir, ignored);
    }
  } cleanup{scratch};

  const fs::path script = scratch / "plot.gp";
  {
    std::ofstream gp(script);
    const fs::path png_tmp = scratch / "plot.png";
    const fs::path svg_tmp = scratch / "plot.svg";
    std::ostringstream body;
    WriteScript(spec, scratch, body);
    gp << "set terminal pngcairo size " << spec.width_px << "," << spec.height_px
       << " font 'Sans,10' noenhanced\nset output " << Quote(png_tmp.string()) << "\n"
       << body.str();
    if (!svg_path.empty()) {
      gp << "set terminal svg size " << spec.width_px << "," << spec.height_px
         << " font 'Sans,10' noenhanced\nset output " << Quote(svg_tmp.string()) << "\nreplot\n";
    }
    gp << "unset output\n";
    if (!gp) throw JobError("cannot write the gnuplot script in " + scratch.string());
  }
  std::string output;
  const int status = RunCommand("gnuplot " + ShellQuote(script.string()), &output);
  if (status != 0) {
    if (GnuplotVersion().empty())
      throw JobError("plot '" + spec.title + "' needs gnuplot (apt-get install gnuplot-nox)");
    throw JobError("gnuplot failed on plot '" + spec.title + "': " + output);
  }
  // Same-folder temporaries, then rename: a reader never sees half a file.
  const auto move_into_place = [&](const fs::path& from, const std::string& to) {
    const fs::path tmp = to + ".tmp";
    fs::copy_file(from, tmp, fs::copy_options::overwrite_existing);
    fs::rename(tmp, to);
  };
  move_into_place(scratch / "plot.png", png_path);
  if (!svg_path.empty()) move_into_place(scratch / "plot.svg", svg_path);
}

}  // namespace twintag::report
