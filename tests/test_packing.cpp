// Random packings checked against independent O(N^2) loops, and find_overlaps against brute force.
#include "setup/packing.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <tuple>

#include "core/constants.hpp"

namespace sphlub {
namespace {

// Own minimum image (round to nearest image), independent of Box::min_image.
Vec3 brute_min_image(const Box& box, Vec3 d) {
  for (int k = 0; k < 3; ++k)
    if (box.periodic[k]) d[k] -= box.length[k] * std::round(d[k] / box.length[k]);
  return d;
}

double brute_min_pair_gap(const Box& box, const std::vector<Vec3>& x, double radius) {
  double g = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j)
      g = std::min(g, brute_min_image(box, x[j] - x[i]).norm() - 2.0 * radius);
  return g;
}

// Box with aspect 1 : 1.2 : 0.8 (so an axis mix-up shows) holding n spheres at phi.
Box box_for(int n, double phi, double radius, bool walls) {
  const double v = n * 4.0 / 3.0 * kPi * radius * radius * radius / phi;
  const double s = std::cbrt(v / (1.0 * 1.2 * 0.8));
  Box b;
  b.length = Vec3(s, 1.2 * s, 0.8 * s);
  b.periodic = {true, true, !walls};
  return b;
}

// Every property a packing promises, checked without the packing code.
void check_packing(const Box& box, bool walls_z, int n, double radius, double min_gap,
                   const PackingResult& r) {
  ASSERT_EQ(r.x.size(), static_cast<std::size_t>(n));
  double wall_min = std::numeric_limits<double>::infinity();
  for (const Vec3& p : r.x) {
    for (int k = 0; k < 3; ++k) {
      const bool bounded = !box.periodic[k] || (k == 2 && walls_z);
      if (bounded) {
        const double lo_gap = p[k] - radius, hi_gap = box.length[k] - p[k] - radius;
        ASSERT_GE(lo_gap, min_gap - 1e-12) << "axis " << k << " p " << p.transpose();
        ASSERT_GE(hi_gap, min_gap - 1e-12) << "axis " << k << " p " << p.transpose();
        wall_min = std::min({wall_min, lo_gap, hi_gap});
      } else {
        ASSERT_GE(p[k], 0.0);
        ASSERT_LT(p[k], box.length[k]);
      }
    }
  }
  Box pbox = box;
  if (walls_z) pbox.periodic[2] = false;
  const double pair_min = brute_min_pair_gap(pbox, r.x, radius);
  EXPECT_GE(pair_min, min_gap - 1e-12);
  EXPECT_NEAR(r.phi, n * 4.0 / 3.0 * kPi * std::pow(radius, 3) / box.volume(), 1e-14);
  // The reported gap is the true minimum whenever the closest pair is within the cell range.
  const double true_min = std::min(pair_min, wall_min);
  EXPECT_GE(r.min_gap, true_min - 1e-12);
  if (pair_min < 2.0 * (radius + 0.5 * min_gap) * 1.001 - 2.0 * radius || wall_min <= pair_min) {
    EXPECT_NEAR(r.min_gap, true_min, 1e-12);
  }
  EXPECT_GT(r.iterations, 0);
}

class PackingPhi : public ::testing::TestWithParam<std::tuple<double, bool>> {};

TEST_P(PackingPhi, ReachesPhiWithGaps) {
  const auto [phi, walls] = GetParam();
  for (const double min_gap : {0.0, 0.02}) {
    const int n = 400;
    const double radius = 1.0;
    const Box box = box_for(n, phi, radius, walls);
    const PackingResult r = generate_packing(box, walls, n, radius, min_gap, 12345);
    check_packing(box, walls, n, radius, min_gap, r);
    EXPECT_NEAR(r.phi, phi, 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(PhiAndWalls, PackingPhi,
                         ::testing::Combine(::testing::Values(0.3, 0.45, 0.55), ::testing::Bool()),
                         [](const auto& info) {
                           const int phi100 =
                               static_cast<int>(std::lround(std::get<0>(info.param) * 100));
                           return "phi" + std::to_string(phi100) +
                                  (std::get<1>(info.param) ? "_walls" : "_periodic");
                         });

TEST(Packing, OtherRadiusAndSmallN) {
  // A radius other than 1 and N = 200: scale must enter everywhere.
  const double radius = 0.37;
  const Box box = box_for(200, 0.5, radius, true);
  const PackingResult r = generate_packing(box, true, 200, radius, 0.01, 7);
  check_packing(box, true, 200, radius, 0.01, r);
  // A single sphere.
  const Box one = box_for(1, 0.01, 1.0, false);
  const PackingResult r1 = generate_packing(one, false, 1, 1.0, 0.0, 7);
  ASSERT_EQ(r1.x.size(), 1u);
  EXPECT_TRUE(std::isinf(r1.min_gap));
}

TEST(Packing, WallsOverridePeriodicZAndOtherBoundedAxes) {
  // walls_z bounds z even if the box says periodic.
  Box box = box_for(300, 0.5, 1.0, false);
  ASSERT_TRUE(box.periodic[2]);
  const PackingResult r = generate_packing(box, true, 300, 1.0, 0.05, 3);
  check_packing(box, true, 300, 1.0, 0.05, r);
  // A non-periodic x without walls is bounded by the faces too.
  Box bx = box_for(300, 0.5, 1.0, false);
  bx.periodic[0] = false;
  const PackingResult rx = generate_packing(bx, false, 300, 1.0, 0.05, 3);
  check_packing(bx, false, 300, 1.0, 0.05, rx);
}

TEST(Packing, DeterministicForSeedAndSeedsDiffer) {
  const Box box = box_for(300, 0.5, 1.0, true);
  const PackingResult a = generate_packing(box, true, 300, 1.0, 0.01, 42);
  const PackingResult b = generate_packing(box, true, 300, 1.0, 0.01, 42);
  const PackingResult c = generate_packing(box, true, 300, 1.0, 0.01, 43);
  ASSERT_EQ(a.x.size(), b.x.size());
  for (std::size_t i = 0; i < a.x.size(); ++i) {
    for (int k = 0; k < 3; ++k) ASSERT_EQ(a.x[i][k], b.x[i][k]) << i;  // bit-identical
  }
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.min_gap, b.min_gap);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.x.size(); ++i) differ += (a.x[i] - c.x[i]).norm() > 1e-6;
  EXPECT_GT(differ, a.x.size() * 9 / 10);
}

TEST(Packing, LargeSystems) {
  // N = 10^4 at phi = 0.4 (periodic and walls) and N = 500 at 0.55 pack without overlap; the
  // iteration budget inside generate_packing bounds the work (speed is measured in bench/).
  struct Case {
    int n;
    double phi;
    bool walls;
  };
  for (const Case c : {Case{500, 0.55, false}, Case{500, 0.55, true}, Case{10000, 0.4, false},
                       Case{10000, 0.4, true}}) {
    const Box box = box_for(c.n, c.phi, 1.0, c.walls);
    const PackingResult r = generate_packing(box, c.walls, c.n, 1.0, 0.0, 1);
    if (c.n <= 500) {
      check_packing(box, c.walls, c.n, 1.0, 0.0, r);
    } else {
      // O(N) check here (find_overlaps is itself tested against brute force below).
      Box pbox = box;
      if (c.walls) pbox.periodic[2] = false;
      EXPECT_TRUE(find_overlaps(pbox, r.x, std::vector<double>(r.x.size(), 1.0), 0.0).empty());
      EXPECT_GE(r.min_gap, 0.0);
    }
  }
}

template <class F>
std::string packing_error_message(F&& f) {
  try {
    f();
  } catch (const PackingError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a PackingError";
  return "";
}

TEST(Packing, RejectsBadInput) {
  const Box box = box_for(400, 0.5, 1.0, false);
  // phi above 0.55.
  {
    const Box b6 = box_for(400, 0.6, 1.0, false);
    const std::string m =
        packing_error_message([&] { generate_packing(b6, false, 400, 1.0, 0.0, 1); });
    EXPECT_NE(m.find("cannot be packed"), std::string::npos) << m;
    EXPECT_NE(m.find("0 < phi <= 0.55"), std::string::npos) << m;
  }
  // phi = 0.55 within the 1e-12 slack is accepted.
  {
    const Box b = box_for(400, 0.55 * (1.0 + 1e-13), 1.0, false);
    EXPECT_NO_THROW(generate_packing(b, false, 400, 1.0, 0.0, 1));
  }
  EXPECT_NE(
      packing_error_message([&] { generate_packing(box, false, 0, 1.0, 0.0, 1); }).find("n >= 1"),
      std::string::npos);
  EXPECT_NE(
      packing_error_message([&] { generate_packing(box, false, -3, 1.0, 0.0, 1); }).find("n >= 1"),
      std::string::npos);
  for (const double bad_r : {0.0, -1.0, std::nan("")}) {
    const std::string m =
        packing_error_message([&] { generate_packing(box, false, 10, bad_r, 0.0, 1); });
    EXPECT_NE(m.find("radius"), std::string::npos) << m;
  }
  for (const double bad_g : {-0.1, std::nan("")}) {
    const std::string m =
        packing_error_message([&] { generate_packing(box, false, 10, 1.0, bad_g, 1); });
    EXPECT_NE(m.find("min_gap"), std::string::npos) << m;
  }
  // Periodic length below 2 (2 radius + min_gap) = 4.2: says which axis and why.
  {
    Box small;
    small.length = Vec3(20.0, 4.1, 20.0);
    const std::string m =
        packing_error_message([&] { generate_packing(small, false, 2, 1.0, 0.1, 1); });
    EXPECT_NE(m.find("L_y"), std::string::npos) << m;
    EXPECT_NE(m.find("two images"), std::string::npos) << m;
    small.length = Vec3(20.0, 4.2, 20.0);
    EXPECT_NO_THROW(generate_packing(small, false, 2, 1.0, 0.1, 1));
  }
  // Bounded length that cannot hold a sphere with its wall gaps.
  {
    Box slab;
    slab.length = Vec3(20.0, 20.0, 2.1);
    const std::string m =
        packing_error_message([&] { generate_packing(slab, true, 2, 1.0, 0.1, 1); });
    EXPECT_NE(m.find("L_z"), std::string::npos) << m;
  }
  // Non-convergence: phi = 0.55 but min_gap 0.3 makes the effective phi ~0.84, beyond any
  // random packing. Must throw (bounded iterations), not hang.
  {
    const Box b = box_for(60, 0.55, 1.0, false);
    const std::string m =
        packing_error_message([&] { generate_packing(b, false, 60, 1.0, 0.3, 1); });
    EXPECT_TRUE(m.find("jammed") != std::string::npos ||
                m.find("did not converge") != std::string::npos)
        << m;
    EXPECT_NE(m.find("lower phi or min_gap"), std::string::npos) << m;
  }
}

TEST(Packing, VolumeFractionAndCount) {
  Box box;
  box.length = Vec3(10.0, 20.0, 30.0);
  const double vs = 4.0 / 3.0 * kPi;
  EXPECT_NEAR(volume_fraction(box, false, 100, 1.0), 100 * vs / 6000.0, 1e-15);
  EXPECT_DOUBLE_EQ(volume_fraction(box, true, 100, 1.0), volume_fraction(box, false, 100, 1.0));
  EXPECT_NEAR(volume_fraction(box, false, 10, 2.0), 10 * vs * 8.0 / 6000.0, 1e-15);
  // 0.3 * 6000 / 4.18879 = 429.72 -> 430; 0.1 * 6000 / 4.18879 = 143.24 -> 143.
  EXPECT_EQ(sphere_count_for_phi(box, 0.3, 1.0), 430);
  EXPECT_EQ(sphere_count_for_phi(box, 0.1, 1.0), 143);
  EXPECT_EQ(sphere_count_for_phi(box, 0.0, 1.0), 0);
  EXPECT_THROW(sphere_count_for_phi(box, 0.3, 0.0), PackingError);
  EXPECT_THROW(sphere_count_for_phi(box, -0.1, 1.0), PackingError);
  EXPECT_THROW(sphere_count_for_phi(box, 0.5, 1e-6), PackingError);  // beyond int
}

// ---- find_overlaps ------------------------------------------------------------------------

std::vector<std::pair<IndexPair, double>> brute_overlaps(const Box& box, const std::vector<Vec3>& x,
                                                         const std::vector<double>& r, double tol) {
  std::vector<std::pair<IndexPair, double>> out;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j) {
      const double gap = brute_min_image(box, x[j] - x[i]).norm() - r[i] - r[j];
      if (gap < -tol)
        out.push_back({IndexPair{static_cast<std::int32_t>(i), static_cast<std::int32_t>(j)}, gap});
    }
  return out;
}

void expect_same_overlaps(const std::vector<std::pair<IndexPair, double>>& a,
                          const std::vector<std::pair<IndexPair, double>>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].first, b[k].first) << k;
    EXPECT_NEAR(a[k].second, b[k].second, 1e-12) << k;
  }
}

TEST(FindOverlaps, MatchesBruteForce) {
  std::mt19937_64 rng(99);
  const auto u = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  for (const bool walls : {false, true}) {
    Box box;
    box.length = Vec3(18.0, 22.0, 15.0);
    box.periodic = {true, true, !walls};
    std::vector<Vec3> x;
    std::vector<double> r;
    for (int i = 0; i < 600; ++i) {
      Vec3 p(u() * box.length.x(), u() * box.length.y(), u() * box.length.z());
      // Some positions unwrapped by whole periods, some outside a bounded z.
      if (i % 7 == 0) p.x() += 2.0 * box.length.x();
      if (i % 11 == 0) p.y() -= box.length.y();
      if (i % 13 == 0) p.z() += walls ? 3.0 : box.length.z();
      x.push_back(p);
      r.push_back(0.5 + 0.6 * u());  // polydisperse
    }
    for (const double tol : {0.0, 0.05, -0.05}) {
      const auto got = find_overlaps(box, x, r, tol);
      const auto want = brute_overlaps(box, x, r, tol);
      EXPECT_FALSE(want.empty());
      expect_same_overlaps(got, want);
    }
  }
}

TEST(FindOverlaps, TinyPeriodicBoxAndEdgeCases) {
  // Box smaller than twice the cutoff: 1 or 2 cells per axis, each pair still reported once.
  std::mt19937_64 rng(5);
  const auto u = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  Box box;
  box.length = Vec3(3.0, 5.0, 9.0);
  std::vector<Vec3> x;
  std::vector<double> r(40, 1.0);
  for (int i = 0; i < 40; ++i) x.emplace_back(u() * 3.0, u() * 5.0, u() * 9.0);
  expect_same_overlaps(find_overlaps(box, x, r, 0.0), brute_overlaps(box, x, r, 0.0));
  // Touching exactly is not an overlap at tolerance 0; coincident centres are.
  Box big;
  big.length = Vec3(50.0, 50.0, 50.0);
  const std::vector<Vec3> xt{Vec3(10, 10, 10), Vec3(12, 10, 10), Vec3(30, 30, 30),
                             Vec3(30, 30, 30)};
  const auto o = find_overlaps(big, xt, std::vector<double>(4, 1.0), 0.0);
  ASSERT_EQ(o.size(), 1u);
  EXPECT_EQ(o[0].first, (IndexPair{2, 3}));
  EXPECT_DOUBLE_EQ(o[0].second, -2.0);
  EXPECT_TRUE(find_overlaps(big, {}, {}, 0.0).empty());
  EXPECT_THROW(find_overlaps(big, xt, std::vector<double>(3, 1.0), 0.0), std::invalid_argument);
}

TEST(FindOverlaps, PackingHasNone) {
  const Box box = box_for(400, 0.55, 1.0, false);
  const PackingResult p = generate_packing(box, false, 400, 1.0, 0.0, 8);
  EXPECT_TRUE(find_overlaps(box, p.x, std::vector<double>(p.x.size(), 1.0), 0.0).empty());
  // Slightly larger radii make the closest pairs overlap; brute force agrees.
  const std::vector<double> big(p.x.size(), 1.01);
  const auto got = find_overlaps(box, p.x, big, 0.0);
  EXPECT_FALSE(got.empty());
  expect_same_overlaps(got, brute_overlaps(box, p.x, big, 0.0));
}

}  // namespace
}  // namespace sphlub
