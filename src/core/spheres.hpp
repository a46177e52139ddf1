// The rigid spheres: one array per field (structure of arrays).
// Units: lengths in a, velocities in a F0/(eta0 a^2) (i.e. a per time unit eta0 a^2/F0),
// angular velocities in F0/(eta0 a^2), masses in eta0^2 a^3/F0, moments of inertia in eta0^2
// a^5/F0.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/types.hpp"

namespace sphlub {

struct Spheres {
  std::vector<Vec3> x;      // centre position
  std::vector<Vec3> v;      // centre velocity
  std::vector<Vec3> omega;  // angular velocity
  std::vector<double> radius;
  std::vector<double> mass;
  std::vector<double> inertia;  // moment of inertia (2/5) m a^2 for a solid sphere
  // periodic image counters: the unwrapped centre is x + image * L (per periodic direction)
  std::vector<std::array<std::int32_t, 3>> image;
  // orientation as a unit quaternion (w, x, y, z), advanced with omega in the drift; the
  // spheres' physics does not depend on it, it is there for visualisation and analysis
  std::vector<std::array<double, 4>> orientation;

  std::size_t size() const { return x.size(); }

  void resize(std::size_t n) {
    x.resize(n, Vec3::Zero());
    v.resize(n, Vec3::Zero());
    omega.resize(n, Vec3::Zero());
    radius.resize(n, 1.0);
    mass.resize(n, 1.0);
    inertia.resize(n, 0.4);
    image.resize(n, {0, 0, 0});
    orientation.resize(n, {1.0, 0.0, 0.0, 0.0});
  }

  // Appends a sphere at rest-free state; mass and inertia from a density (units eta0^2/F0).
  void add(const Vec3& pos, double r, double density, const Vec3& vel = Vec3::Zero(),
           const Vec3& w = Vec3::Zero()) {
    constexpr double kPi = 3.14159265358979323846;
    const double m = density * 4.0 / 3.0 * kPi * r * r * r;
    x.push_back(pos);
    v.push_back(vel);
    omega.push_back(w);
    radius.push_back(r);
    mass.push_back(m);
    inertia.push_back(0.4 * m * r * r);
    image.push_back({0, 0, 0});
    orientation.push_back({1.0, 0.0, 0.0, 0.0});
  }

  double max_radius() const {
    double r = 0.0;
    for (double ri : radius) r = ri > r ? ri : r;
    return r;
  }
};

// Total linear momentum (m a F0/(eta0 a^2)) and kinetic energy, translational plus rotational
// (F0 a).
inline Vec3 total_momentum(const Spheres& s) {
  Vec3 p = Vec3::Zero();
  for (std::size_t i = 0; i < s.size(); ++i) p += s.mass[i] * s.v[i];
  return p;
}
inline double kinetic_energy(const Spheres& s) {
  double e = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    e += 0.5 * s.mass[i] * s.v[i].squaredNorm() + 0.5 * s.inertia[i] * s.omega[i].squaredNorm();
  }
  return e;
}

}  // namespace sphlub
