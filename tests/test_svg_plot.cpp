// The SVG plot writer (src/io/svg_plot): well-formed output, escaping, ticks, robustness.
#include "io/svg_plot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace sphlub {
namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A small well-formedness check: tags nest and close, text holds no raw '<', and every '&' starts
// one of the five predefined entities. Returns an empty string when fine, else what went wrong.
std::string xml_problem(const std::string& doc) {
  std::vector<std::string> open;
  std::size_t i = 0;
  bool root_seen = false;
  while (i < doc.size()) {
    const char c = doc[i];
    if (c == '&') {
      bool ok = false;
      for (const char* e : {"&amp;", "&lt;", "&gt;", "&quot;", "&apos;"}) {
        if (doc.compare(i, std::char_traits<char>::length(e), e) == 0) ok = true;
      }
      if (!ok) return "bare '&' at " + std::to_string(i);
      ++i;
      continue;
    }
    if (c != '<') {
      ++i;
      continue;
    }
    const std::size_t end = doc.find('>', i);
    if (end == std::string::npos) return "unterminated tag at " + std::to_string(i);
    std::string tag = doc.substr(i + 1, end - i - 1);
    if (tag.find('<') != std::string::npos) return "'<' inside a tag at " + std::to_string(i);
    i = end + 1;
    if (tag.front() == '?') {
      if (tag.back() != '?') return "bad processing instruction";
      continue;
    }
    if (tag.front() == '/') {
      const std::string name = tag.substr(1);
      if (open.empty() || open.back() != name) return "unexpected </" + name + ">";
      open.pop_back();
      continue;
    }
    const bool self_closing = tag.back() == '/';
    const std::string name = tag.substr(0, tag.find_first_of(" \t\n/"));
    if (open.empty()) {
      if (root_seen) return "second root element <" + name + ">";
      root_seen = true;
    }
    if (!self_closing) open.push_back(name);
  }
  if (!open.empty()) return "unclosed <" + open.back() + ">";
  if (!root_seen) return "no root element";
  return "";
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::path(::testing::TempDir()) / name).string();
}

PlotSpec example_spec() {
  PlotSpec spec;
  spec.title = "Squeeze force: exact < asymptote & friends";
  spec.xlabel = "gap s/a";
  spec.ylabel = "F / (6 pi eta a V)";
  PlotSeries a{"exact \"series\"", {}, {}, {}, true, false};
  PlotSeries b{"data <SPH>", {}, {}, {}, false, true};
  for (int i = 0; i <= 10; ++i) {
    a.x.push_back(i);
    a.y.push_back(0.5 * i * i);
    b.x.push_back(i + 0.5);
    b.y.push_back(0.5 * i * i + 3.0);
    b.yerr.push_back(1.0 + 0.1 * i);
  }
  spec.series = {a, b};
  return spec;
}

TEST(SvgPlot, WritesWellFormedFileWithEscapedLabels) {
  const std::string path = temp_path("sphlub_test_plot.svg");
  write_svg_plot(path, example_spec());
  const std::string svg = read_file(path);
  ASSERT_FALSE(svg.empty());
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("<svg xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos);
  EXPECT_EQ(xml_problem(svg), "");
  EXPECT_NE(svg.find("Squeeze force: exact &lt; asymptote &amp; friends"), std::string::npos);
  EXPECT_NE(svg.find("exact &quot;series&quot;"), std::string::npos);
  EXPECT_NE(svg.find("data &lt;SPH&gt;"), std::string::npos);
  EXPECT_NE(svg.find(">gap s/a</text>"), std::string::npos);
  EXPECT_EQ(svg.find("<SPH>"), std::string::npos);
  // One polyline for the line series, circles and error bars for the other, in distinct colours.
  EXPECT_NE(svg.find("<polyline"), std::string::npos);
  EXPECT_NE(svg.find("<circle"), std::string::npos);
  EXPECT_NE(svg.find("stroke=\"#1f77b4\""), std::string::npos);
  EXPECT_NE(svg.find("fill=\"#ff7f0e\""), std::string::npos);
  std::filesystem::remove(path);
}

TEST(SvgPlot, LinearAxisHasNiceTicks) {
  PlotSpec spec;
  spec.series.push_back({"", {0.0, 10.0}, {-0.3, 0.7}, {}, true, false});
  const std::string svg = render_svg_plot(spec);
  EXPECT_EQ(xml_problem(svg), "");
  for (const char* label :
       {">0</text>", ">2</text>", ">4</text>", ">10</text>", ">-0.4</text>", ">0.8</text>"}) {
    EXPECT_NE(svg.find(label), std::string::npos) << label;
  }
  EXPECT_EQ(svg.find("0.30000"), std::string::npos);  // no round-off digits in labels
}

TEST(SvgPlot, LogAxesSkipNonPositiveAndNonFiniteData) {
  PlotSpec spec;
  spec.title = "log-log";
  spec.log_x = spec.log_y = true;
  const double nan = std::nan(""), inf = INFINITY;
  spec.series.push_back({"mixed",
                         {-1.0, 0.0, 1e-3, 1e-2, nan, 1e-1, 1.0, inf, 1e2},
                         {1.0, 2.0, 0.5, 5.0, 3.0, -2.0, 50.0, 1.0, 1e3},
                         {0.1, 0.1, 0.1, 10.0, 0.1, 0.1, 5.0, nan, 0.0},
                         true,
                         true});
  spec.series.push_back({"all invalid", {-1.0, 0.0}, {1.0, 2.0}, {}, true, true});
  std::string svg;
  ASSERT_NO_THROW(svg = render_svg_plot(spec));
  EXPECT_EQ(xml_problem(svg), "");
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  EXPECT_EQ(svg.find("inf"), std::string::npos);
  // Drawable points span x in [1e-3, 1e2], y in [0.5, 1e3] (the bar 5 +- 10 is cut at the axis):
  // decade ticks labelled as powers of ten.
  EXPECT_NE(svg.find(">-3</tspan></text>"), std::string::npos);
  EXPECT_NE(svg.find(">3</tspan></text>"), std::string::npos);

  PlotSpec empty;
  empty.log_x = empty.log_y = true;
  empty.series.push_back({"none", {-1.0}, {-1.0}, {}, true, false});
  ASSERT_NO_THROW(svg = render_svg_plot(empty));
  EXPECT_EQ(xml_problem(svg), "");
}

TEST(SvgPlot, EmptyAndConstantSeries) {
  PlotSpec spec;
  EXPECT_EQ(xml_problem(render_svg_plot(spec)), "");
  spec.series.push_back({"flat", {1.0, 2.0, 3.0}, {5.0, 5.0, 5.0}, {}, true, false});
  const std::string svg = render_svg_plot(spec);
  EXPECT_EQ(xml_problem(svg), "");
  EXPECT_EQ(svg.find("nan"), std::string::npos);
}

TEST(SvgPlot, ManySeriesCycleColours) {
  PlotSpec spec;
  for (int k = 0; k < 12; ++k) {
    spec.series.push_back(
        {"s" + std::to_string(k), {0.0, 1.0}, {double(k), k + 1.0}, {}, true, false});
  }
  const std::string svg = render_svg_plot(spec);
  EXPECT_EQ(xml_problem(svg), "");
  EXPECT_NE(svg.find("stroke-dasharray"), std::string::npos);  // the second cycle is dashed
}

TEST(SvgPlot, ErrorsNameTheProblem) {
  PlotSpec bad;
  bad.series.push_back({"short", {1.0, 2.0}, {1.0}, {}, true, false});
  EXPECT_THROW(render_svg_plot(bad), std::invalid_argument);
  const std::string path = "/nonexistent-directory-sphlub/plot.svg";
  try {
    write_svg_plot(path, example_spec());
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sphlub
