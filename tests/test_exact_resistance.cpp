// The exact bispherical squeeze series (reference/exact_resistance) against the memo's table
// (data/reference/two_sphere_resistance_table.csv) and against the lubrication asymptotes.
#include "reference/exact_resistance.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace sphlub {
namespace {

struct TableRow {
  std::string geometry;
  double gap = 0.0;
  double exact = 0.0;
  double exact_half_unit = 0.0;  // half a unit of the last printed digit
  bool has_asymptote = false;
  double asymptote = 0.0;
  double asymptote_half_unit = 0.0;
};

double half_unit_of_last_digit(const std::string& text) {
  const auto dot = text.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(text.size() - dot - 1);
  return 0.5 * std::pow(10.0, -decimals);
}

std::vector<TableRow> read_table() {
  const std::string path =
      std::string(SPHLUB_SOURCE_DIR) + "/data/reference/two_sphere_resistance_table.csv";
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::vector<TableRow> rows;
  std::string line;
  bool header_seen = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (!header_seen) {
      header_seen = true;
      continue;
    }
    std::vector<std::string> field;
    std::stringstream ss(line);
    std::string f;
    while (std::getline(ss, f, ',')) field.push_back(f);
    if (field.size() < 3) throw std::runtime_error(path + ": bad row '" + line + "'");
    TableRow r;
    r.geometry = field[0];
    r.gap = std::stod(field[1]);
    r.exact = std::stod(field[2]);
    r.exact_half_unit = half_unit_of_last_digit(field[2]);
    if (field.size() > 3 && !field[3].empty()) {
      r.has_asymptote = true;
      r.asymptote = std::stod(field[3]);
      r.asymptote_half_unit = half_unit_of_last_digit(field[3]);
    }
    rows.push_back(r);
  }
  return rows;
}

// The table is printed to 4-6 significant digits: agree to 1e-4 relative or, if larger, to half a
// unit of the last printed digit.
double table_tolerance(double value, double half_unit) {
  return std::max(1e-4 * std::fabs(value), half_unit);
}

TEST(ExactResistance, TableHasBothGeometries) {
  const auto rows = read_table();
  const auto count = [&](const char* g) {
    return std::count_if(rows.begin(), rows.end(),
                         [&](const TableRow& r) { return r.geometry == g; });
  };
  EXPECT_EQ(count("sphere_sphere"), 9);
  EXPECT_EQ(count("sphere_wall"), 7);
}

TEST(ExactResistance, MatchesMemoTable) {
  for (const auto& r : read_table()) {
    SCOPED_TRACE(r.geometry + " gap/a = " + std::to_string(r.gap));
    double computed = 0.0;
    if (r.geometry == "sphere_sphere") {
      computed = two_sphere_squeeze_exact(r.gap);
    } else if (r.geometry == "sphere_wall") {
      computed = sphere_wall_exact(r.gap);
    } else {
      FAIL() << "unknown geometry " << r.geometry;
    }
    EXPECT_NEAR(computed, r.exact, table_tolerance(r.exact, r.exact_half_unit));
  }
}

TEST(ExactResistance, AsymptoteMatchesMemoColumn) {
  for (const auto& r : read_table()) {
    if (!r.has_asymptote) continue;
    SCOPED_TRACE("s/a = " + std::to_string(r.gap));
    EXPECT_NEAR(two_sphere_squeeze_asymptote(r.gap), r.asymptote, r.asymptote_half_unit);
  }
}

// Far apart the spheres do not see each other: each feels Stokes drag 6 pi eta a (V/2), the sphere
// far from the wall 6 pi eta a U. First corrections: method of reflections, +3/(4 (2 + s)) for the
// pair's relative motion (each sphere sits in the other's Stokeslet), 9/(8 (1 + delta)) for the
// wall (Lorentz 1907). Checked only to the next order, O(1/gap^2).
TEST(ExactResistance, FarFieldLimits) {
  for (double gap : {50.0, 200.0, 1000.0}) {
    SCOPED_TRACE("gap/a = " + std::to_string(gap));
    const double pair = two_sphere_squeeze_exact(gap);
    const double wall = sphere_wall_exact(gap);
    const double r = 2.0 + gap;  // centre distance / a
    EXPECT_NEAR(pair, 0.5 * (1.0 + 1.5 / r), 2.0 / (r * r));
    EXPECT_NEAR(wall, 1.0 + 9.0 / (8.0 * (1.0 + gap)), 2.0 / ((1.0 + gap) * (1.0 + gap)));
  }
}

TEST(ExactResistance, MonotoneInGap) {
  double last_pair = 0.0, last_wall = 0.0;
  for (double gap = 10.0; gap > 1e-4; gap *= 0.7) {
    const double pair = two_sphere_squeeze_exact(gap);
    const double wall = sphere_wall_exact(gap);
    EXPECT_GT(pair, last_pair) << gap;
    EXPECT_GT(wall, last_wall) << gap;
    last_pair = pair;
    last_wall = wall;
  }
}

TEST(ExactResistance, ConvergedToRequestedTolerance) {
  for (double gap : {1.0, 1e-2, 1e-4}) {
    EXPECT_NEAR(two_sphere_squeeze_exact(gap, 1e-8), two_sphere_squeeze_exact(gap),
                2e-8 * two_sphere_squeeze_exact(gap));
    EXPECT_NEAR(sphere_wall_exact(gap, 1e-8), sphere_wall_exact(gap),
                2e-8 * sphere_wall_exact(gap));
  }
}

// exact - asymptote = (c_series - c_quoted) + O(s ln s). The remainder after subtracting only the
// singular terms, R(s) = exact - 1/(4s) - (9/40) ln(1/s), must therefore converge at the rate s ln
// s: |R(s) - R(s/1000)| <= C s ln(1/s) with an O(0.1) coefficient (C = 0.2 bounds it for s <= 0.1).
// The limit is compared with the quoted O(1) constant to the precision it is quoted with.
TEST(ExactResistance, TwoSphereConvergesToAsymptote) {
  const auto remainder = [](double s) {
    return two_sphere_squeeze_exact(s) - (0.25 / s + 0.225 * std::log(1.0 / s));
  };
  for (double s : {1e-1, 1e-2, 1e-3, 1e-4}) {
    SCOPED_TRACE("s/a = " + std::to_string(s));
    EXPECT_LE(std::fabs(remainder(s) - remainder(1e-3 * s)), 0.2 * s * std::log(1.0 / s));
  }
  double last = INFINITY;
  for (double s : {1e-1, 1e-2, 1e-3, 1e-4, 1e-5}) {
    const double diff = std::fabs(two_sphere_squeeze_exact(s) - two_sphere_squeeze_asymptote(s));
    EXPECT_LT(diff, last) << s;
    EXPECT_LE(diff, 0.2 * s * std::log(1.0 / s) + 5e-5) << s;
    last = diff;
  }
  // R(1e-7) is the limit to ~2e-7; 0.6728 is quoted to 4 decimals.
  EXPECT_NEAR(remainder(1e-7), 0.6728, 5e-5);
}

// Same for the wall. The quoted Cox & Brenner (1967) constant 0.971264 is 1.6e-5 below the limit of
// the series (R(1e-7) = 0.971280), so it is compared to 2e-5; that offset is < 2e-8 of the force
// at delta/a = 1e-3 and does not affect any use of the asymptote.
TEST(ExactResistance, SphereWallConvergesToAsymptote) {
  const auto remainder = [](double d) {
    return sphere_wall_exact(d) - (1.0 / d + 0.2 * std::log(1.0 / d));
  };
  for (double d : {1e-1, 1e-2, 1e-3, 1e-4}) {
    SCOPED_TRACE("delta/a = " + std::to_string(d));
    EXPECT_LE(std::fabs(remainder(d) - remainder(1e-3 * d)), 0.2 * d * std::log(1.0 / d));
  }
  double last = INFINITY;
  for (double d : {1e-1, 1e-2, 1e-3, 1e-4, 1e-5}) {
    const double diff = std::fabs(sphere_wall_exact(d) - sphere_wall_asymptote(d));
    EXPECT_LT(diff, last) << d;
    EXPECT_LE(diff, 0.2 * d * std::log(1.0 / d) + 2e-5) << d;
    last = diff;
  }
  EXPECT_NEAR(remainder(1e-7), 0.971264, 2e-5);
}

TEST(ExactResistance, RejectsBadGaps) {
  EXPECT_THROW(two_sphere_squeeze_exact(0.0), std::domain_error);
  EXPECT_THROW(two_sphere_squeeze_exact(-1.0), std::domain_error);
  EXPECT_THROW(two_sphere_squeeze_exact(NAN), std::domain_error);
  EXPECT_THROW(sphere_wall_exact(0.0), std::domain_error);
  EXPECT_THROW(sphere_wall_exact(INFINITY), std::domain_error);
  EXPECT_THROW(sphere_wall_exact(1.0, 0.0), std::domain_error);
}

}  // namespace
}  // namespace sphlub
