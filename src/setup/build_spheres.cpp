#include "setup/build_spheres.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <string>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "io/sphere_files.hpp"
#include "setup/packing.hpp"

namespace sphlub {

namespace {

// The most spheres a scene's packing may hold (the range of spheres.n), and the largest phi it
// can reach (the range of spheres.phi).
constexpr double kMaxPackedSpheres = 1e8;
constexpr double kMaxPackingPhi = 0.55;

// gdot* = 6 pi eta0 a^2 gdot / F0 and the Stokes number take the sphere radius as the unit of
// length a: under applied shear every radius must be 1 (lengths are given in units of it).
template <class KeyOf>
void check_unit_radius(const Scene& sc, const Spheres& s, const std::string& file, KeyOf key_of) {
  if (!(sc.walls.enabled && sc.walls.gdot_star > 0.0)) return;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (std::abs(s.radius[i] - 1.0) > 1e-12)
      throw InputError(file, key_of(i),
                       fmt::format("radius {} under applied shear: the unit of length a is the "
                                   "sphere radius (gdot*, St and the repulsion are written for "
                                   "a = 1), so every radius must be 1; give lengths in units of "
                                   "the radius",
                                   format_number(s.radius[i])));
  }
}

}  // namespace

double sphere_density(const Scene& sc) {
  const double gdot0 = sc.geometry().nominal_shear_rate();
  return sc.spheres.stokes > 0.0 && gdot0 > 0.0 ? sc.spheres.stokes * sc.solvent.eta0 / gdot0
                                                : sc.spheres.density;
}

long packed_sphere_count(const Scene& sc) {
  const std::string& file = sc.name;
  const Geometry geo = sc.geometry();
  const auto& sp = sc.spheres;
  if (sp.n > 0) return sp.n;
  // the count is bounded (as spheres.n is) before anything is allocated for it
  const double v_sphere = 4.0 / 3.0 * kPi * sp.radius * sp.radius * sp.radius;
  if (sp.phi * geo.box.volume() / v_sphere > kMaxPackedSpheres)
    throw InputError(file, "box.length",
                     fmt::format("phi = {:g} in a box of volume {:.6g} a^3 needs {:.3g} spheres, "
                                 "more than the {:g} a packing may hold: shrink the box or "
                                 "lower spheres.phi",
                                 sp.phi, geo.box.volume(), sp.phi * geo.box.volume() / v_sphere,
                                 kMaxPackedSpheres));
  long n = 0;
  try {
    n = sphere_count_for_phi(geo.box, sp.phi, sp.radius);
  } catch (const PackingError& e) {
    throw InputError(file, "spheres.phi", e.what());
  }
  // rounding to a whole sphere must not carry phi past what the packing allows
  if (n > 1 &&
      volume_fraction(geo.box, geo.walls.enabled, static_cast<int>(n), sp.radius) > kMaxPackingPhi)
    --n;
  return n;
}

Spheres build_spheres(const Scene& sc) {
  const std::string& file = sc.name;
  const Geometry geo = sc.geometry();
  Spheres s;
  const auto& sp = sc.spheres;
  std::vector<Vec3> vel, omg;
  const double density = sphere_density(sc);
  if (sp.source == "packing") {
    const double v_sphere = 4.0 / 3.0 * kPi * sp.radius * sp.radius * sp.radius;
    const long n = packed_sphere_count(sc);
    if (n < 1) throw InputError(file, "spheres.phi", "the box holds no sphere at this phi");
    PackingResult pk;
    try {
      pk = generate_packing(geo.box, geo.walls.enabled, static_cast<int>(n), sp.radius, sp.min_gap,
                            static_cast<std::uint64_t>(sp.seed));
    } catch (const PackingError& e) {
      // blame min_gap when the spheres fit but not with min_gap/2 added to their radius
      const double phi_n = static_cast<double>(n) * v_sphere / geo.box.volume();
      const double phi_eff = phi_n * std::pow(1.0 + 0.5 * sp.min_gap / sp.radius, 3);
      const bool gap_too_large =
          sp.min_gap > 0.0 && phi_eff > kMaxPackingPhi && phi_n <= kMaxPackingPhi;
      throw InputError(file,
                       gap_too_large ? "spheres.min_gap"
                       : sp.n > 0    ? "spheres.n"
                                     : "spheres.phi",
                       e.what());
    }
    for (const Vec3& x : pk.x) s.add(x, sp.radius, density);
    check_unit_radius(sc, s, file, [](std::size_t) { return std::string("spheres.radius"); });
  } else {
    const std::string path = sc.directory.empty() || std::filesystem::path(sp.file).is_absolute()
                                 ? sp.file
                                 : (std::filesystem::path(sc.directory) / sp.file).string();
    const LoadedSpheres ld = sp.source == "csv" ? read_sphere_csv(path) : read_lammps_data(path);
    if (ld.x.empty()) throw InputError(path, "", "the file holds no sphere");
    for (std::size_t i = 0; i < ld.x.size(); ++i) {
      Vec3 x = ld.x[i];
      if (ld.has_box) x -= ld.box_lo;  // LAMMPS boxes may start anywhere; ours start at 0
      s.add(geo.box.wrap(x), ld.radius[i], density);
    }
    if (ld.has_box) {
      const Vec3 len = ld.box_hi - ld.box_lo;
      if ((len - geo.box.length).cwiseAbs().maxCoeff() > 1e-9 * len.maxCoeff()) {
        throw InputError(
            path, "box",
            fmt::format("the file's box [{:.6g} {:.6g} {:.6g}] differs from the scene's "
                        "box.length [{:.6g} {:.6g} {:.6g}]",
                        len.x(), len.y(), len.z(), geo.box.length.x(), geo.box.length.y(),
                        geo.box.length.z()));
      }
    }
    check_unit_radius(sc, s, path, [](std::size_t i) { return fmt::format("sphere {}", i + 1); });
    vel = ld.v;
    omg = ld.omega;
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (geo.walls.enabled && (geo.wall_gap(s.x[i], s.radius[i], 0) < 0.0 ||
                                geo.wall_gap(s.x[i], s.radius[i], 1) < 0.0)) {
        throw InputError(
            path, fmt::format("sphere {}", i + 1),
            fmt::format("overlaps a wall (z = {:.6g}, radius {:.6g}, walls at 0 and {:.6g})",
                        s.x[i].z(), s.radius[i], geo.box.length.z()));
      }
    }
    constexpr std::size_t kMaxListed = 1000;  // bounds the search in a file of coincident spheres
    const auto overlaps = find_overlaps(geo.box, s.x, s.radius, 0.0, kMaxListed);
    if (!overlaps.empty()) {
      const auto& [p, gap] = overlaps.front();
      std::string more;
      for (std::size_t k = 1; k < std::min<std::size_t>(overlaps.size(), 5); ++k)
        more += fmt::format("{}{} and {}", k > 1 ? ", " : "; also ", overlaps[k].first.i + 1,
                            overlaps[k].first.j + 1);
      throw InputError(
          path, fmt::format("spheres {} and {}", p.i + 1, p.j + 1),
          fmt::format(
              "overlap (surface gap {:.6g} a{}; {} overlapping pairs{}): spheres must not "
              "overlap",
              gap, more, overlaps.size(),
              overlaps.size() >= kMaxListed ? " or more (the search stopped there)" : " in all"));
    }
  }
  // initial velocities
  const double gdot = geo.nominal_shear_rate();
  std::mt19937_64 rng(static_cast<std::uint64_t>(sp.seed) ^ 0x9e3779b97f4a7c15ULL);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (sp.velocities == "affine") {
      s.v[i] = Vec3(gdot * (s.x[i].z() - 0.5 * geo.box.length.z()), 0.0, 0.0);
      s.omega[i] = Vec3(0.0, 0.5 * gdot, 0.0);  // half the vorticity of v_x = gdot z
    } else if (sp.velocities == "random") {
      s.v[i] = sp.velocity_scale * Vec3(normal(rng), normal(rng), normal(rng));
      s.omega[i] = sp.velocity_scale * Vec3(normal(rng), normal(rng), normal(rng)) / s.radius[i];
    } else if (sp.velocities == "file") {
      s.v[i] = vel[i];
      s.omega[i] = omg[i];
    }
  }
  return s;
}

}  // namespace sphlub
