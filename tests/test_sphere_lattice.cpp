// Spheres cut from the SPH lattice (src/boundary/sphere_lattice): every lattice point is fluid,
// a boundary particle of exactly the sphere it lies in (within the shell), or removed; counts
// against the lattice volume of the shell; periodic images.
#include <gtest/gtest.h>

#include <cmath>

#include "boundary/sphere_lattice.hpp"
#include "core/constants.hpp"

using namespace sphlub;

namespace {

std::vector<Vec3> lattice(const Box& box, double dx) {
  std::vector<Vec3> x;
  const int n[3] = {static_cast<int>(std::lround(box.length.x() / dx)),
                    static_cast<int>(std::lround(box.length.y() / dx)),
                    static_cast<int>(std::lround(box.length.z() / dx))};
  for (int i = 0; i < n[0]; ++i)
    for (int j = 0; j < n[1]; ++j)
      for (int l = 0; l < n[2]; ++l) x.emplace_back((i + 0.5) * dx, (j + 0.5) * dx, (l + 0.5) * dx);
  return x;
}

}  // namespace

TEST(SphereLattice, ClassifiesAgainstBruteForce) {
  Box box;
  box.length = Vec3(8.0, 8.0, 8.0);
  const double dx = 0.25;
  const std::vector<Vec3> pts = lattice(box, dx);
  Spheres s;
  s.add(Vec3(4.1, 3.9, 4.05), 1.0, 1.0);
  s.add(Vec3(0.3, 7.6, 1.2), 1.0, 1.0);  // straddles three periodic faces
  s.add(Vec3(6.2, 1.5, 6.3), 0.8, 1.0);
  const double shell = 4 * dx, gap = 0.1 * dx;
  const SphereCarving c = carve_spheres(box, pts, s, shell, gap);
  long boundary = 0, core = 0, outside = 0;
  for (std::size_t p = 0; p < pts.size(); ++p) {
    int want = SphereCarving::kFluid;
    bool in_core = false;
    for (std::size_t k = 0; k < s.size(); ++k) {
      const Vec3 b = box.min_image(pts[p] - s.x[k]);
      const double r = b.norm(), a = s.radius[k];
      if (r <= a) {
        want = a - r < shell ? static_cast<int>(k) : SphereCarving::kRemoved;
        in_core = want == SphereCarving::kRemoved;
        if (want >= 0) {
          EXPECT_LT((c.offset[p] - b).norm(), 1e-14);
        }
      } else if (r < a + gap && want == SphereCarving::kFluid) {
        want = SphereCarving::kRemoved;
      }
    }
    ASSERT_EQ(c.owner[p], want) << p;
    if (want >= 0) ++boundary;
    if (want == SphereCarving::kRemoved) (in_core ? core : outside) += 1;
  }
  EXPECT_EQ(c.boundary, boundary);
  EXPECT_EQ(c.removed_core, core);
  EXPECT_EQ(c.removed_outside, outside);
  EXPECT_EQ(c.fluid + c.boundary + c.removed_core + c.removed_outside,
            static_cast<long>(pts.size()));
  // the shell's lattice count approaches its volume / dx^3: (4/3) pi (a^3 - (a - shell)^3) / dx^3
  // for the unit spheres (a/dx = 4: the count of a lattice ball has O(surface) fluctuations of
  // a few %)
  long n0 = 0;
  for (int o : c.owner) n0 += o == 0;
  const double v = 4.0 / 3.0 * kPi * (1.0 - std::pow(1.0 - shell, 3)) / (dx * dx * dx);
  EXPECT_NEAR(n0 / v, 1.0, 0.05);
}
