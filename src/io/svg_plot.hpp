// A small, dependency-free SVG writer for result plots (x-y series, optional error bars, linear or
// logarithmic axes). Meant for validation reports and quick looks, not publication typesetting.
#pragma once
#include <string>
#include <vector>

namespace sphlub {

struct PlotSeries {
  std::string label;         // legend entry; an empty label is left out of the legend
  std::vector<double> x, y;  // same length
  std::vector<double> yerr;  // optional: empty, or one symmetric error bar per point
  bool line = true;          // join the points (broken at points that cannot be drawn)
  bool markers = false;      // draw a circle at each point
};

struct PlotSpec {
  std::string title, xlabel, ylabel;
  bool log_x = false, log_y = false;
  std::vector<PlotSeries> series;
};

// Writes the plot as a standalone SVG file. Axis ranges cover all drawable points and error bars;
// linear axes get "nice" ticks (1, 2 or 5 times a power of ten), log axes decade ticks (with
// minor ticks at 2..9 when few decades are shown). Points with a non-finite coordinate, or a
// non-positive one on a log axis, are skipped (a line is broken there); an error bar reaching
// below zero on a log axis is cut at the axis. Series colours cycle through a 10-colour palette.
// Text is XML-escaped. Throws std::invalid_argument if a series' x, y (or non-empty yerr) differ
// in length, std::runtime_error naming the path if the file cannot be written.
void write_svg_plot(const std::string& path, const PlotSpec& spec);

// The SVG document write_svg_plot writes (same rules, no file).
std::string render_svg_plot(const PlotSpec& spec);

}  // namespace sphlub
