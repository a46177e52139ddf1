#include "io/svg_plot.hpp"

#include "io/output_files.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <string>

namespace sphlub {
namespace {

// Canvas and plot-area geometry in SVG user units (pixels).
constexpr double kWidth = 800.0, kHeight = 500.0;
constexpr double kLeft = 85.0, kTop = 50.0, kBottom = 420.0;
constexpr double kTickLength = 5.0;

// A colour-blind-friendlier 10-colour cycle (the "tab10" palette of matplotlib).
constexpr const char* kPalette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                    "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
constexpr std::size_t kPaletteSize = sizeof(kPalette) / sizeof(kPalette[0]);

std::string escape_xml(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// Coordinates with two decimals (locale-independent: only digits, '-' and '.').
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

struct Tick {
  double position;    // in axis coordinates (log10 of the value on a log axis)
  std::string label;  // SVG text content (may contain a <tspan>); empty for a minor tick
};

struct Axis {
  bool log = false;
  double lo = 0.0, hi = 1.0;  // axis coordinates
  std::vector<Tick> major, minor;

  // Axis coordinate of a data value; the caller has checked that it is drawable.
  double coord(double v) const { return log ? std::log10(v) : v; }
  double fraction(double v) const { return (coord(v) - lo) / (hi - lo); }
};

bool drawable(double v, bool log) {
  return std::isfinite(v) && (!log || v > 0.0);
}

// Label of the linear tick i * step, with as many decimals as the step needs.
std::string linear_label(double value, double step, double max_abs) {
  if (std::fabs(value) < 1e-9 * step) return "0";
  char buf[48];
  if (max_abs >= 1e5 || max_abs < 1e-3) {
    const int digits = std::max(0, static_cast<int>(std::floor(std::log10(max_abs) + 1e-9)) -
                                       static_cast<int>(std::floor(std::log10(step) + 1e-9)));
    std::snprintf(buf, sizeof buf, "%.*e", digits, value);
  } else {
    const int decimals = std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)));
    std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  }
  return buf;
}

// 1, 2 or 5 times a power of ten, close to raw.
double nice_step(double raw) {
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / p;
  return (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0) * p;
}

Axis make_linear_axis(double lo, double hi) {
  Axis axis;
  if (!(lo <= hi)) {  // no data
    lo = 0.0;
    hi = 1.0;
  }
  const double scale = std::max(std::fabs(lo), std::fabs(hi));
  if (hi - lo <= 1e-12 * scale) {  // a single value: open a window around it
    const double pad = scale > 0.0 ? 0.1 * scale : 1.0;
    lo -= pad;
    hi += pad;
  }
  const double step = nice_step((hi - lo) / 5.0);
  const double first = std::floor(lo / step + 1e-9);
  const double last = std::ceil(hi / step - 1e-9);
  axis.lo = first * step;
  axis.hi = last * step;
  const double max_abs = std::max(std::fabs(axis.lo), std::fabs(axis.hi));
  for (double i = first; i <= last + 0.5; i += 1.0) {
    axis.major.push_back({i * step, linear_label(i * step, step, max_abs)});
  }
  return axis;
}

std::string decade_label(int k) {
  if (k == 0) return "1";
  if (k == 1) return "10";
  return "10<tspan dy=\"-6\" font-size=\"9\">" + std::to_string(k) + "</tspan>";
}

Axis make_log_axis(double lo, double hi) {
  Axis axis;
  axis.log = true;
  if (!(lo <= hi)) {  // no positive data
    lo = 1.0;
    hi = 10.0;
  }
  const int first = static_cast<int>(std::floor(std::log10(lo) + 1e-9));
  int last = static_cast<int>(std::ceil(std::log10(hi) - 1e-9));
  if (last <= first) last = first + 1;
  axis.lo = first;
  axis.hi = last;
  const int decades = last - first;
  const int stride = (decades + 7) / 8;  // at most ~8 labelled decades
  for (int k = first; k <= last; ++k) {
    if ((k - first) % stride == 0) {
      axis.major.push_back({static_cast<double>(k), decade_label(k)});
    } else {
      axis.minor.push_back({static_cast<double>(k), ""});
    }
    if (decades <= 6 && k < last) {
      for (int m = 2; m <= 9; ++m) axis.minor.push_back({k + std::log10(m), ""});
    }
  }
  return axis;
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
};

void check_series(const PlotSeries& s) {
  if (s.x.size() != s.y.size() || (!s.yerr.empty() && s.yerr.size() != s.y.size())) {
    throw std::invalid_argument("write_svg_plot: series '" + s.label +
                                "': x, y and yerr must have the same length (" +
                                std::to_string(s.x.size()) + ", " + std::to_string(s.y.size()) +
                                ", " + std::to_string(s.yerr.size()) + ")");
  }
}

}  // namespace

std::string render_svg_plot(const PlotSpec& spec) {
  for (const auto& s : spec.series) check_series(s);

  // Data ranges over the drawable points and their error bars.
  Range xr, yr;
  for (const auto& s : spec.series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!drawable(s.x[i], spec.log_x) || !drawable(s.y[i], spec.log_y)) continue;
      xr.add(s.x[i]);
      yr.add(s.y[i]);
      if (!s.yerr.empty() && std::isfinite(s.yerr[i])) {
        const double e = std::fabs(s.yerr[i]);
        yr.add(s.y[i] + e);
        if (drawable(s.y[i] - e, spec.log_y)) yr.add(s.y[i] - e);
      }
    }
  }
  const Axis ax = spec.log_x ? make_log_axis(xr.lo, xr.hi) : make_linear_axis(xr.lo, xr.hi);
  const Axis ay = spec.log_y ? make_log_axis(yr.lo, yr.hi) : make_linear_axis(yr.lo, yr.hi);

  // The legend sits right of the plot area; its width follows the longest label.
  std::size_t legend_entries = 0, longest = 0;
  for (const auto& s : spec.series) {
    if (s.label.empty()) continue;
    ++legend_entries;
    longest = std::max(longest, s.label.size());
  }
  const double legend_width =
      legend_entries ? std::min(240.0, 45.0 + 7.0 * static_cast<double>(longest)) : 0.0;
  const double right = kWidth - 25.0 - (legend_entries ? legend_width + 15.0 : 0.0);

  const auto px = [&](double v) { return kLeft + ax.fraction(v) * (right - kLeft); };
  const auto py = [&](double v) { return kBottom - ay.fraction(v) * (kBottom - kTop); };
  const auto px_axis = [&](double c) {
    return kLeft + (c - ax.lo) / (ax.hi - ax.lo) * (right - kLeft);
  };
  const auto py_axis = [&](double c) {
    return kBottom - (c - ay.lo) / (ay.hi - ay.lo) * (kBottom - kTop);
  };

  std::string o;
  o += "<?xml version=\"1.0\" encoding=\"UTF-8\" standalone=\"no\"?>\n";
  o += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" + num(kWidth) +
       "\" height=\"" + num(kHeight) + "\" viewBox=\"0 0 " + num(kWidth) + " " + num(kHeight) +
       "\" font-family=\"DejaVu Sans, Arial, Helvetica, sans-serif\" font-size=\"12\">\n";
  o += "<title>" + escape_xml(spec.title) + "</title>\n";
  o += "<rect x=\"0\" y=\"0\" width=\"" + num(kWidth) + "\" height=\"" + num(kHeight) +
       "\" fill=\"white\"/>\n";
  o += "<defs><clipPath id=\"plot-area\"><rect x=\"" + num(kLeft) + "\" y=\"" + num(kTop) +
       "\" width=\"" + num(right - kLeft) + "\" height=\"" + num(kBottom - kTop) +
       "\"/></clipPath></defs>\n";

  // Grid at the major ticks, then tick marks and labels.
  o += "<g stroke=\"#e4e4e4\" stroke-width=\"1\">\n";
  for (const auto& t : ax.major) {
    o += "<line x1=\"" + num(px_axis(t.position)) + "\" y1=\"" + num(kTop) + "\" x2=\"" +
         num(px_axis(t.position)) + "\" y2=\"" + num(kBottom) + "\"/>\n";
  }
  for (const auto& t : ay.major) {
    o += "<line x1=\"" + num(kLeft) + "\" y1=\"" + num(py_axis(t.position)) + "\" x2=\"" +
         num(right) + "\" y2=\"" + num(py_axis(t.position)) + "\"/>\n";
  }
  o += "</g>\n<g stroke=\"black\" stroke-width=\"1\">\n";
  for (const auto* ticks : {&ax.major, &ax.minor}) {
    const double len = ticks == &ax.major ? kTickLength : 0.6 * kTickLength;
    for (const auto& t : *ticks) {
      o += "<line x1=\"" + num(px_axis(t.position)) + "\" y1=\"" + num(kBottom) + "\" x2=\"" +
           num(px_axis(t.position)) + "\" y2=\"" + num(kBottom + len) + "\"/>\n";
    }
  }
  for (const auto* ticks : {&ay.major, &ay.minor}) {
    const double len = ticks == &ay.major ? kTickLength : 0.6 * kTickLength;
    for (const auto& t : *ticks) {
      o += "<line x1=\"" + num(kLeft - len) + "\" y1=\"" + num(py_axis(t.position)) + "\" x2=\"" +
           num(kLeft) + "\" y2=\"" + num(py_axis(t.position)) + "\"/>\n";
    }
  }
  o += "</g>\n<g fill=\"black\">\n";
  for (const auto& t : ax.major) {
    o += "<text x=\"" + num(px_axis(t.position)) + "\" y=\"" + num(kBottom + kTickLength + 15.0) +
         "\" text-anchor=\"middle\">" + t.label + "</text>\n";
  }
  for (const auto& t : ay.major) {
    o += "<text x=\"" + num(kLeft - kTickLength - 4.0) + "\" y=\"" +
         num(py_axis(t.position) + 4.0) + "\" text-anchor=\"end\">" + t.label + "</text>\n";
  }
  o += "</g>\n";

  // Title and axis labels.
  const double mid_x = 0.5 * (kLeft + right), mid_y = 0.5 * (kTop + kBottom);
  o += "<text x=\"" + num(mid_x) + "\" y=\"30\" text-anchor=\"middle\" font-size=\"15\">" +
       escape_xml(spec.title) + "</text>\n";
  o += "<text x=\"" + num(mid_x) + "\" y=\"" + num(kBottom + 45.0) +
       "\" text-anchor=\"middle\" font-size=\"13\">" + escape_xml(spec.xlabel) + "</text>\n";
  o += "<text x=\"20\" y=\"" + num(mid_y) + "\" text-anchor=\"middle\" font-size=\"13\" " +
       "transform=\"rotate(-90 20 " + num(mid_y) + ")\">" + escape_xml(spec.ylabel) + "</text>\n";

  // Series, clipped to the plot area.
  o += "<g clip-path=\"url(#plot-area)\">\n";
  for (std::size_t k = 0; k < spec.series.size(); ++k) {
    const auto& s = spec.series[k];
    const std::string colour = kPalette[k % kPaletteSize];
    const std::string dash = k >= kPaletteSize ? " stroke-dasharray=\"6 3\"" : "";
    o += "<g>\n";
    // Error bars with short caps; on a log axis a bar reaching zero or below is cut at the axis.
    if (!s.yerr.empty()) {
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        if (!drawable(s.x[i], spec.log_x) || !drawable(s.y[i], spec.log_y) ||
            !std::isfinite(s.yerr[i])) {
          continue;
        }
        const double e = std::fabs(s.yerr[i]);
        const double x = px(s.x[i]);
        const double top = py(s.y[i] + e);
        const bool has_lower = drawable(s.y[i] - e, spec.log_y);
        const double bottom = has_lower ? py(s.y[i] - e) : kBottom;
        o += "<path fill=\"none\" stroke=\"" + colour + "\" stroke-width=\"1\" d=\"M" + num(x) +
             " " + num(top) + "V" + num(bottom) + "M" + num(x - 3.0) + " " + num(top) + "H" +
             num(x + 3.0);
        if (has_lower) o += "M" + num(x - 3.0) + " " + num(bottom) + "H" + num(x + 3.0);
        o += "\"/>\n";
      }
    }
    // The line, broken into runs of drawable points.
    if (s.line) {
      std::string points;
      std::size_t run = 0;
      const auto flush = [&] {
        if (run >= 2) {
          o += "<polyline fill=\"none\" stroke=\"" + colour + "\" stroke-width=\"1.8\"" + dash +
               " stroke-linejoin=\"round\" points=\"" + points + "\"/>\n";
        }
        points.clear();
        run = 0;
      };
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        if (!drawable(s.x[i], spec.log_x) || !drawable(s.y[i], spec.log_y)) {
          flush();
          continue;
        }
        if (run) points += ' ';
        points += num(px(s.x[i])) + "," + num(py(s.y[i]));
        ++run;
      }
      flush();
    }
    if (s.markers) {
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        if (!drawable(s.x[i], spec.log_x) || !drawable(s.y[i], spec.log_y)) continue;
        o += "<circle cx=\"" + num(px(s.x[i])) + "\" cy=\"" + num(py(s.y[i])) +
             "\" r=\"3.5\" fill=\"" + colour + "\" stroke=\"white\" stroke-width=\"0.8\"/>\n";
      }
    }
    o += "</g>\n";
  }
  o += "</g>\n";

  // Frame over the data.
  o += "<rect x=\"" + num(kLeft) + "\" y=\"" + num(kTop) + "\" width=\"" + num(right - kLeft) +
       "\" height=\"" + num(kBottom - kTop) + "\" fill=\"none\" stroke=\"black\"/>\n";

  // Legend.
  if (legend_entries) {
    const double lx = right + 15.0, ly = kTop;
    o += "<rect x=\"" + num(lx) + "\" y=\"" + num(ly) + "\" width=\"" + num(legend_width) +
         "\" height=\"" + num(10.0 + 20.0 * static_cast<double>(legend_entries)) +
         "\" fill=\"white\" stroke=\"#999999\"/>\n";
    double row = ly + 20.0;
    for (std::size_t k = 0; k < spec.series.size(); ++k) {
      const auto& s = spec.series[k];
      if (s.label.empty()) continue;
      const std::string colour = kPalette[k % kPaletteSize];
      const std::string dash = k >= kPaletteSize ? " stroke-dasharray=\"6 3\"" : "";
      if (s.line || !s.markers) {
        o += "<line x1=\"" + num(lx + 8.0) + "\" y1=\"" + num(row - 4.0) + "\" x2=\"" +
             num(lx + 30.0) + "\" y2=\"" + num(row - 4.0) + "\" stroke=\"" + colour +
             "\" stroke-width=\"1.8\"" + dash + "/>\n";
      }
      if (s.markers) {
        o += "<circle cx=\"" + num(lx + 19.0) + "\" cy=\"" + num(row - 4.0) +
             "\" r=\"3.5\" fill=\"" + colour + "\"/>\n";
      }
      o += "<text x=\"" + num(lx + 37.0) + "\" y=\"" + num(row) + "\">" + escape_xml(s.label) +
           "</text>\n";
      row += 20.0;
    }
  }
  o += "</svg>\n";
  return o;
}

void write_svg_plot(const std::string& path, const PlotSpec& spec) {
  write_file_atomic(path, render_svg_plot(spec));
}

}  // namespace sphlub
