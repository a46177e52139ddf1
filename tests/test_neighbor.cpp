// VerletList against the brute-force oracle, plus the skin / rebuild logic and input errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "boundary/geometry.hpp"
#include "core/box.hpp"
#include "neighbor/verlet_list.hpp"
#include "reference/brute_force_pairs.hpp"

namespace sphlub {
namespace {

using Rng = std::mt19937_64;

Box make_box(double lx, double ly, double lz, bool px = true, bool py = true, bool pz = true) {
  Box b;
  b.length = Vec3(lx, ly, lz);
  b.periodic = {px, py, pz};
  return b;
}

std::string describe(const Box& b, double cutoff, double skin, std::size_t n) {
  std::ostringstream os;
  os << "L=(" << b.length.transpose() << ") periodic=(" << b.periodic[0] << b.periodic[1]
     << b.periodic[2] << ") cutoff=" << cutoff << " skin=" << skin << " N=" << n;
  return os.str();
}

Vec3 random_unit(Rng& rng) {
  std::normal_distribution<double> g;
  Vec3 u(g(rng), g(rng), g(rng));
  return u / u.norm();
}

// Uniform in the box; in bounded directions also slightly outside [0, L] (a sphere may poke
// through a wall between steps).
std::vector<Vec3> uniform_config(const Box& box, std::size_t n, Rng& rng) {
  std::vector<Vec3> x(n);
  for (auto& p : x) {
    for (int k = 0; k < 3; ++k) {
      const double lo = box.periodic[k] ? 0.0 : -0.1 * box.length[k] - 0.2;
      const double hi = box.periodic[k] ? box.length[k] : 1.1 * box.length[k] + 0.2;
      p[k] = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    p = box.wrap(p);
  }
  return x;
}

// Clusters of near-contact spheres (centre distance 2 + tiny gap), plus pairs placed a hair
// inside and outside `rc`, some of them straddling a periodic boundary. Positions are wrapped.
std::vector<Vec3> clustered_config(const Box& box, std::size_t n, double rc, Rng& rng) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<Vec3> x;
  x.reserve(n);
  auto anywhere = [&] {
    return Vec3(u01(rng) * box.length[0], u01(rng) * box.length[1], u01(rng) * box.length[2]);
  };
  while (x.size() < n) {
    const double r = u01(rng);
    if (x.empty() || r < 0.05) {
      x.push_back(box.wrap(anywhere()));
    } else if (r < 0.85) {
      const Vec3& base = x[std::uniform_int_distribution<std::size_t>(0, x.size() - 1)(rng)];
      const double gap = std::pow(10.0, -6.0 + 5.0 * u01(rng));
      x.push_back(box.wrap(base + (2.0 + gap) * random_unit(rng)));
    } else {
      const Vec3& base = x[std::uniform_int_distribution<std::size_t>(0, x.size() - 1)(rng)];
      const double s = u01(rng) < 0.5 ? 1.0 - 1e-12 : 1.0 + 1e-12;
      x.push_back(box.wrap(base + s * rc * random_unit(rng)));
    }
  }
  return x;
}

::testing::AssertionResult sorted_half_list(const std::vector<IndexPair>& p) {
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (p[k].i >= p[k].j) return ::testing::AssertionFailure() << "pair " << k << " has i >= j";
    if (k > 0 && !(p[k - 1] < p[k]))
      return ::testing::AssertionFailure() << "pairs " << k - 1 << ", " << k << " out of order";
  }
  return ::testing::AssertionSuccess();
}

// Equality with a short diagnostic instead of dumping two long vectors.
::testing::AssertionResult same_pairs(const std::vector<IndexPair>& got,
                                      const std::vector<IndexPair>& want) {
  if (got == want) return ::testing::AssertionSuccess();
  std::vector<IndexPair> missing, extra;
  std::set_difference(want.begin(), want.end(), got.begin(), got.end(),
                      std::back_inserter(missing));
  std::set_difference(got.begin(), got.end(), want.begin(), want.end(), std::back_inserter(extra));
  auto f = ::testing::AssertionFailure();
  f << got.size() << " pairs vs oracle " << want.size() << "; missing " << missing.size()
    << ", extra " << extra.size();
  if (!missing.empty()) f << "; first missing (" << missing[0].i << "," << missing[0].j << ")";
  if (!extra.empty()) f << "; first extra (" << extra[0].i << "," << extra[0].j << ")";
  return f;
}

// Builds with (cutoff, skin) and compares with the oracle at cutoff + skin.
void expect_matches_oracle(const Box& box, const std::vector<Vec3>& x, double cutoff, double skin) {
  SCOPED_TRACE(describe(box, cutoff, skin, x.size()));
  VerletList list(cutoff, skin);
  EXPECT_TRUE(list.update(box, x));
  EXPECT_TRUE(sorted_half_list(list.pairs()));
  EXPECT_TRUE(same_pairs(list.pairs(), brute_force_pairs(box, x, cutoff + skin)));
}

// Number of spheres giving about `per_rc3` centres per (cutoff + skin)^3, at least a few.
std::size_t count_for(const Box& box, double rc, double per_rc3) {
  return std::max<std::size_t>(8,
                               static_cast<std::size_t>(per_rc3 * box.volume() / (rc * rc * rc)));
}

TEST(VerletList, OracleFullyPeriodicCube) {
  Rng rng(1);
  const Box box = make_box(20.0, 20.0, 20.0);
  for (double cutoff : {1.0, 2.5, 4.0}) {
    for (double skin : {0.0, 0.3}) {
      for (int rep = 0; rep < 3; ++rep) {
        const std::size_t n = 400 + 200 * rep;
        expect_matches_oracle(box, uniform_config(box, n, rng), cutoff, skin);
        expect_matches_oracle(box, clustered_config(box, n, cutoff + skin, rng), cutoff, skin);
      }
    }
  }
}

// Exactly 2, 3, 4 and many cells per direction (in all combinations, so non-cubic boxes too),
// including the smallest allowed periodic length L = 2 (cutoff + skin).
TEST(VerletList, OracleCellCountsPerDirection) {
  Rng rng(2);
  const double cutoff = 2.5, skin = 0.2, rc = cutoff + skin;
  const std::vector<double> widths = {2.0, 2.5, 3.0, 3.7, 4.2, 11.3};  // in units of rc
  for (double wx : widths) {
    for (double wy : widths) {
      for (double wz : {2.0, 3.5, 4.5, 9.0}) {
        const Box box = make_box(wx * rc, wy * rc, wz * rc);
        const std::size_t n = std::min<std::size_t>(1500, count_for(box, rc, 2.0));
        expect_matches_oracle(box, uniform_config(box, n, rng), cutoff, skin);
        expect_matches_oracle(box, clustered_config(box, n, rc, rng), cutoff, skin);
      }
    }
  }
}

TEST(VerletList, OracleNonCubicSeveralCutoffs) {
  Rng rng(3);
  const std::vector<Box> boxes = {make_box(9.0, 31.0, 17.5), make_box(40.0, 6.0, 6.0),
                                  make_box(13.0, 13.0, 50.0)};
  for (const Box& box : boxes) {
    for (double cutoff : {1.2, 2.0, 2.5, 2.9}) {
      for (double skin : {0.0, 0.1}) {
        const std::size_t n = std::min<std::size_t>(2000, count_for(box, cutoff + skin, 1.5));
        expect_matches_oracle(box, uniform_config(box, n, rng), cutoff, skin);
        expect_matches_oracle(box, clustered_config(box, n, cutoff + skin, rng), cutoff, skin);
      }
    }
  }
}

// Periodic in x, y, walls normal to z: positions anywhere in [0, L_z] and a little outside. A
// bounded direction may be narrower than 2 (cutoff + skin), even narrower than the cutoff.
TEST(VerletList, OracleWallsBoundedZ) {
  Rng rng(4);
  for (double lz : {1.0, 3.0, 5.0, 8.0, 11.0, 30.0}) {
    for (double cutoff : {2.0, 2.5, 3.5}) {
      for (double skin : {0.0, 0.25}) {
        const Box box = make_box(16.0, 12.0, lz, true, true, false);
        const std::size_t n = std::min<std::size_t>(1200, count_for(box, cutoff + skin, 2.0));
        expect_matches_oracle(box, uniform_config(box, n, rng), cutoff, skin);
        expect_matches_oracle(box, clustered_config(box, n, cutoff + skin, rng), cutoff, skin);
      }
    }
  }
}

TEST(VerletList, OracleFullyBoundedAndMixed) {
  Rng rng(5);
  const std::vector<Box> boxes = {make_box(15.0, 15.0, 15.0, false, false, false),
                                  make_box(15.0, 6.0, 20.0, false, true, false),
                                  make_box(5.4, 30.0, 7.0, true, false, true)};
  for (const Box& box : boxes) {
    const std::size_t n = count_for(box, 2.7, 2.0);
    expect_matches_oracle(box, uniform_config(box, n, rng), 2.5, 0.2);
    expect_matches_oracle(box, clustered_config(box, n, 2.7, rng), 2.5, 0.2);
  }
}

// Positions handed over unwrapped (shifted by whole box lengths) give the same pairs.
TEST(VerletList, OracleUnwrappedPositions) {
  Rng rng(6);
  const Box box = make_box(14.0, 19.0, 11.0);
  std::vector<Vec3> x = uniform_config(box, 700, rng);
  std::uniform_int_distribution<int> shift(-3, 3);
  for (auto& p : x) {
    for (int k = 0; k < 3; ++k) p[k] += shift(rng) * box.length[k];
  }
  expect_matches_oracle(box, x, 2.5, 0.2);
}

// Lattice spacing exactly equal to rc: the face neighbours sit exactly at rc and must be excluded
// (strictly below rc); just above rc they are all in. Covers 2, 3 and 4 cells per direction.
TEST(VerletList, ExactTiesAtCutoffOnLattice) {
  const double s = 2.5;
  for (int m : {2, 3, 4, 6}) {
    const Box box = make_box(m * s, m * s, m * s);
    std::vector<Vec3> x;
    for (int a = 0; a < m; ++a)
      for (int b = 0; b < m; ++b)
        for (int c = 0; c < m; ++c) x.emplace_back(a * s, b * s, c * s);
    SCOPED_TRACE(m);
    VerletList at(s, 0.0);
    at.update(box, x);
    EXPECT_TRUE(at.pairs().empty());
    if (m == 2) continue;  // L = 2 rc: a larger cutoff would be rejected
    const double above = std::nextafter(s, 10.0);
    VerletList over(above, 0.0);
    over.update(box, x);
    EXPECT_EQ(over.pairs().size(), 3 * x.size());  // 6 face neighbours per site, each pair once
    EXPECT_TRUE(same_pairs(over.pairs(), brute_force_pairs(box, x, above)));
  }
}

TEST(VerletList, EmptyAndSingleSphere) {
  const Box box = make_box(10.0, 10.0, 10.0);
  VerletList list(2.5, 0.2);
  EXPECT_TRUE(list.update(box, {}));
  EXPECT_TRUE(list.pairs().empty());
  EXPECT_TRUE(list.update(box, {Vec3(1.0, 2.0, 3.0)}));  // size changed: rebuild
  EXPECT_TRUE(list.pairs().empty());
}

// A few spheres in a huge box: correct, and the cell grid does not blow up the memory.
TEST(VerletList, DiluteHugeBox) {
  Rng rng(7);
  const Box box = make_box(2000.0, 1500.0, 1000.0);
  std::vector<Vec3> x = uniform_config(box, 60, rng);
  for (int k = 0; k < 20; ++k) x.push_back(box.wrap(x[k] + 2.1 * random_unit(rng)));
  VerletList list(2.5, 0.2);
  list.update(box, x);
  EXPECT_TRUE(same_pairs(list.pairs(), brute_force_pairs(box, x, 2.7)));
  EXPECT_GE(list.pairs().size(), 20u);
  EXPECT_LT(list.memory_bytes(), std::size_t{1} << 20);
}

// Moves below skin/2 keep the list (and it still holds every pair now within `cutoff`); a move
// above skin/2 rebuilds it.
void check_skin_logic(const Box& box, Rng& rng) {
  SCOPED_TRACE(describe(box, 2.5, 0.4, 0));
  const double cutoff = 2.5, skin = 0.4;
  std::vector<Vec3> x0 = clustered_config(box, 800, cutoff + skin, rng);
  VerletList list(cutoff, skin);
  ASSERT_TRUE(list.update(box, x0));
  const std::vector<IndexPair> built = list.pairs();
  std::uniform_real_distribution<double> u01(0.0, 1.0);

  // Each sphere drifts, its total displacement from the build kept below skin/2; positions are
  // wrapped each step as an integrator would.
  std::vector<Vec3> dir(x0.size());
  for (auto& d : dir) d = random_unit(rng);
  for (int step = 1; step <= 10; ++step) {
    std::vector<Vec3> x(x0.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      x[i] = box.wrap(x0[i] + (0.499 * skin * step / 10.0) * dir[i]);
    }
    EXPECT_FALSE(list.update(box, x)) << "step " << step;
    EXPECT_EQ(list.builds(), 1u);
    EXPECT_EQ(list.pairs(), built);
    const std::vector<IndexPair> now = brute_force_pairs(box, x, cutoff);
    EXPECT_TRUE(std::includes(built.begin(), built.end(), now.begin(), now.end()))
        << "step " << step << ": a pair within the cutoff is missing from the list";
  }
  // One sphere past skin/2.
  std::vector<Vec3> x = x0;
  x[17] = box.wrap(x0[17] + 0.501 * skin * random_unit(rng));
  EXPECT_TRUE(list.update(box, x));
  EXPECT_EQ(list.builds(), 2u);
  EXPECT_TRUE(same_pairs(list.pairs(), brute_force_pairs(box, x, cutoff + skin)));
}

TEST(VerletList, SkinKeepsListAndRebuildsPastHalfSkin) {
  Rng rng(8);
  check_skin_logic(make_box(18.0, 18.0, 18.0), rng);
  check_skin_logic(make_box(18.0, 14.0, 9.0, true, true, false), rng);
}

// A sphere that crosses a periodic face and is wrapped to the other side has moved only a little:
// no rebuild, and its pairs across the boundary are still listed.
TEST(VerletList, WrappingAcrossBoundaryIsNoRebuild) {
  const Box box = make_box(10.0, 10.0, 10.0);
  std::vector<Vec3> x = {Vec3(9.95, 5.0, 5.0), Vec3(1.2, 5.0, 5.0), Vec3(5.0, 0.05, 9.97),
                         Vec3(5.0, 8.0, 1.0), Vec3(3.0, 3.0, 3.0)};
  VerletList list(2.5, 0.4);
  ASSERT_TRUE(list.update(box, x));
  ASSERT_EQ(list.pairs(), brute_force_pairs(box, x, 2.9));
  ASSERT_FALSE(list.pairs().empty());

  std::vector<Vec3> y = x;
  y[0] = box.wrap(x[0] + Vec3(0.1, 0.0, 0.0));   // 9.95 -> 0.05
  y[2] = box.wrap(x[2] + Vec3(0.0, -0.1, 0.1));  // crosses two faces
  EXPECT_NEAR(y[0].x(), 0.05, 1e-12);
  EXPECT_FALSE(list.update(box, y));
  EXPECT_EQ(list.builds(), 1u);
  const auto now = brute_force_pairs(box, y, 2.5);
  EXPECT_TRUE(std::includes(list.pairs().begin(), list.pairs().end(), now.begin(), now.end()));

  // Positions shifted by whole box lengths (an unwrapped trajectory) have not moved at all.
  std::vector<Vec3> z = x;
  z[1] += Vec3(10.0, -20.0, 30.0);
  z[4] -= Vec3(0.0, 10.0, 0.0);
  EXPECT_FALSE(list.update(box, z));
  EXPECT_EQ(list.builds(), 1u);
}

TEST(VerletList, RebuildTriggers) {
  Rng rng(9);
  const Box box = make_box(12.0, 12.0, 12.0);
  const std::vector<Vec3> x = uniform_config(box, 200, rng);

  VerletList zero_skin(2.5, 0.0);
  EXPECT_TRUE(zero_skin.update(box, x));
  EXPECT_FALSE(zero_skin.update(box, x));  // nothing moved: still exact
  std::vector<Vec3> y = x;
  y[3].x() += 1e-9;
  EXPECT_TRUE(zero_skin.update(box, y));  // with no skin any motion invalidates the list

  VerletList list(2.5, 0.3);
  EXPECT_TRUE(list.update(box, x));
  EXPECT_FALSE(list.update(box, x));
  EXPECT_TRUE(list.update(box, x, /*force=*/true));
  EXPECT_EQ(list.builds(), 2u);

  Box bigger = box;
  bigger.length.x() = 12.5;
  EXPECT_TRUE(list.update(bigger, x));
  EXPECT_TRUE(same_pairs(list.pairs(), brute_force_pairs(bigger, x, 2.8)));
  Box walls = bigger;
  walls.periodic[2] = false;
  EXPECT_TRUE(list.update(walls, x));
  EXPECT_TRUE(same_pairs(list.pairs(), brute_force_pairs(walls, x, 2.8)));

  std::vector<Vec3> fewer(x.begin(), x.end() - 1);
  EXPECT_TRUE(list.update(walls, fewer));
  EXPECT_TRUE(same_pairs(list.pairs(), brute_force_pairs(walls, fewer, 2.8)));
}

TEST(VerletList, RejectsTooSmallPeriodicBox) {
  const double cutoff = 2.5, skin = 0.2;
  const double lmin = 2.0 * (cutoff + skin);
  const std::vector<Vec3> x = {Vec3(1.0, 1.0, 1.0), Vec3(3.0, 1.0, 1.0)};
  for (int k = 0; k < 3; ++k) {
    Box box = make_box(20.0, 20.0, 20.0);
    box.length[k] = std::nextafter(lmin, 0.0);
    VerletList list(cutoff, skin);
    try {
      list.update(box, x);
      ADD_FAILURE() << "no throw for direction " << k;
    } catch (const std::invalid_argument& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(std::string("L_") + "xyz"[k]), std::string::npos) << msg;
      EXPECT_NE(msg.find("cutoff + skin"), std::string::npos) << msg;
    }
    box.length[k] = lmin;  // the limit itself is allowed
    EXPECT_NO_THROW(list.update(box, x));
    box.length[k] = 1.0;  // a bounded direction may be arbitrarily thin
    box.periodic[k] = false;
    EXPECT_NO_THROW(list.update(box, x));
  }
  // A failed build leaves the previous list intact.
  VerletList list(cutoff, skin);
  const Box good = make_box(20.0, 20.0, 20.0);
  list.update(good, x);
  EXPECT_THROW(list.update(make_box(5.0, 20.0, 20.0), x), std::invalid_argument);
  EXPECT_EQ(list.builds(), 1u);
  EXPECT_EQ(list.pairs().size(), 1u);
}

TEST(VerletList, RejectsBadParameters) {
  EXPECT_THROW(VerletList(0.0, 0.1), std::invalid_argument);
  EXPECT_THROW(VerletList(-1.0, 0.1), std::invalid_argument);
  EXPECT_THROW(VerletList(std::nan(""), 0.1), std::invalid_argument);
  EXPECT_THROW(VerletList(2.5, -0.1), std::invalid_argument);
  EXPECT_NO_THROW(VerletList(2.5, 0.0));
}

// Geometry::separation (the one pair separation of the spheres' physics) is the nearest periodic
// image, found here by trying every image shift; pair_gap_below and relative_velocity build on it.
TEST(Geometry, SeparationIsTheNearestImage) {
  Geometry geo;
  geo.box = make_box(7.0, 5.0, 9.0, true, true, false);
  geo.walls.enabled = true;
  geo.walls.speed = 2.0;
  Rng rng(11);
  std::uniform_real_distribution<double> u(-3.0, 12.0);
  Spheres s;
  for (int k = 0; k < 200; ++k) {
    const Vec3 x(u(rng), u(rng), std::abs(u(rng)));
    s.add(x, 1.0, 1.0, Vec3(u(rng), u(rng), u(rng)));
  }
  for (int i = 0; i < 200; ++i)
    for (int j = 0; j < 200; j += 7) {
      const Vec3 raw = s.x[i] - s.x[j];
      Vec3 best = raw;
      for (int a = -3; a <= 3; ++a)
        for (int b = -3; b <= 3; ++b) {
          const Vec3 c = raw + Vec3(a * 7.0, b * 5.0, 0.0);
          if (c.squaredNorm() < best.squaredNorm()) best = c;
        }
      const Vec3 d = geo.separation(s.x[i], s.x[j]);
      EXPECT_LT((d - best).norm(), 1e-12) << i << " " << j;
      EXPECT_EQ(geo.relative_velocity(s, i, j), s.v[i] - s.v[j]);
      PairGap g;
      const bool near = pair_gap_below(geo, s, IndexPair{i, j}, 0.5, g);
      EXPECT_EQ(near, i != j && best.norm() - 2.0 < 0.5) << i << " " << j;
      if (near) EXPECT_NEAR(g.gap, best.norm() - 2.0, 1e-12);
    }
}

}  // namespace
}  // namespace sphlub
