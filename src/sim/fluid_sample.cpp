// FluidRun's measurements: velocity profiles against the analytic flows, and the samples
// (kinetic energy, density deviation, wall stress; with spheres eta_r, the stress by effect,
// the bulk shear rate and phi, the smallest gap).
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/constants.hpp"
#include "sim/fluid_run.hpp"
#include "sim/fluid_solver.hpp"

namespace sphlub {

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

double FluidProfile::max_error() const {
  double e = 0.0;
  bool any = false;
  for (std::size_t l = 0; l < value.size(); ++l) {
    if (count[l] == 0 || std::isnan(analytic[l])) continue;
    e = std::max(e, std::abs(value[l] - analytic[l]));
    any = true;
  }
  return any ? e : kNaN;
}

ChannelFlow FluidRun::channel() const {
  return ChannelFlow{scene_.box.length.z(), d_.wall_speed, scene_.fluid.model.body_force.x(),
                     d_.nu};
}

TaylorGreen FluidRun::taylor_green() const {
  return TaylorGreen{scene_.box.length.x(), scene_.fluid.initial_speed, d_.nu};
}

FluidProfile FluidRun::profile() const {
  FluidProfile p;
  p.time = time_;
  const double dx = d_.dx;
  const bool tg = d_.flow == FluidFlow::kTaylorGreen;
  const int axis = tg ? 1 : 2;
  p.coordinate = tg ? "y" : "z";
  p.quantity = tg ? "sum v_x sin kx / sum sin^2 kx (Taylor-Green mode amplitude)" : "<v_x>";
  const long nl = std::lround(scene_.box.length[axis] / dx);
  std::vector<double> sum(nl, 0.0), norm(nl, 0.0);
  p.count.assign(nl, 0);
  const TaylorGreen tgf = taylor_green();
  for (std::size_t i = 0; i < s_.x.size(); ++i) {
    if (s_.is_rigid(i)) continue;
    const Vec3 x = position(i);
    const long l = std::clamp(static_cast<long>(std::floor(x[axis] / dx)), 0L, nl - 1);
    // Taylor-Green: least-squares amplitude of v_x = A sin kx in the layer (unbiased however the
    // particles have moved)
    const double sk = tg ? std::sin(tgf.k() * x.x()) : 1.0;
    sum[l] += s_.v[i].x() * sk;
    norm[l] += sk * sk;
    ++p.count[l];
  }
  const ChannelFlow ch = channel();
  for (long l = 0; l < nl; ++l) {
    const double c = (l + 0.5) * dx;
    p.coord.push_back(c);
    p.value.push_back(p.count[l] && norm[l] > 0.0 ? sum[l] / norm[l] : kNaN);
    p.analytic.push_back(d_.flow == FluidFlow::kChannel ? ch.velocity(c, time_)
                         : tg ? tgf.amplitude(time_) * std::cos(tgf.k() * c)
                              : kNaN);
  }
  return p;
}

FluidSample FluidRun::sample() const {
  FluidSample q;
  q.step = step_count_;
  q.time = time_;
  const double m = solver_->visit([](auto& sph) { return sph.params().mass; });
  std::vector<double> dev;
  dev.reserve(s_.x.size());
  std::size_t i_max = 0;
  for (std::size_t i = 0; i < s_.x.size(); ++i) {
    if (s_.is_rigid(i)) continue;
    q.kinetic += 0.5 * m * s_.v[i].squaredNorm();
    const double di = std::abs(m * s_.d[i] / d_.rho_ref - 1.0);
    dev.push_back(di);
    if (di > q.density_dev || dev.size() == 1) {
      q.density_dev = di;
      i_max = i;
    }
    q.max_speed = std::max(q.max_speed, s_.v[i].norm());
  }
  if (!dev.empty()) {
    const std::size_t k = static_cast<std::size_t>(0.99 * static_cast<double>(dev.size() - 1));
    std::nth_element(dev.begin(), dev.begin() + static_cast<std::ptrdiff_t>(k), dev.end());
    q.density_dev_p99 = dev[k];
    const Vec3 xm = position(i_max);  // scene coordinates, as the spheres and the walls
    q.density_dev_sphere_dist = std::numeric_limits<double>::infinity();
    for (std::size_t b = 0; b < sp_.size(); ++b)
      q.density_dev_sphere_dist =
          std::min(q.density_dev_sphere_dist, geo_.separation(xm, sp_.x[b]).norm() - sp_.radius[b]);
    q.density_dev_wall_dist = scene_.walls.enabled
                                  ? std::min(xm.z(), scene_.box.length.z() - xm.z())
                                  : std::numeric_limits<double>::infinity();
  }
  q.kinetic_analytic = kNaN;
  q.sigma_analytic = kNaN;
  if (d_.flow == FluidFlow::kTaylorGreen) {
    const TaylorGreen tg = taylor_green();
    const double e0 = 0.25 * d_.rho * tg.U * tg.U * scene_.box.length.prod();  // <|u|^2>/2 = U^2/4
    q.kinetic_analytic = e0 * std::exp(-tg.energy_rate() * time_);
  }
  if (scene_.walls.enabled) {
    const double area = scene_.box.length.x() * scene_.box.length.y();
    // eta du/dz as the fluid's pull on each wall: bottom F_x / A, top -F_x / A
    q.sigma[0] = s_.wall_force[0].x() / area;
    q.sigma[1] = -s_.wall_force[1].x() / area;
    if (d_.flow == FluidFlow::kChannel && time_ > 0.0) {
      const ChannelFlow ch = channel();
      q.sigma_analytic = 0.5 * d_.eta * (ch.wall_gradient(0, time_) + ch.wall_gradient(1, time_));
    }
    if (sp_.size() > 0) {
      for (const ForceComponent& c : ff_.components) {
        q.sigma_effects[0] += c.wall_force[0].x() / area;
        q.sigma_effects[1] -= c.wall_force[1].x() / area;
        q.sigma_by_effect.push_back(wall_shear_stress(geo_, c));
        q.virial_xz_by_effect.push_back(c.stress(area * scene_.box.length.z())(0, 2));
      }
      // the fluid's bulk shear rate (physics.md 2.7): v_x(z) of the fluid particles farther than
      // bulk_margin L_z from both walls
      const double lz = scene_.box.length.z(), mg = scene_.output.bulk_margin;
      double sz = 0.0, sv = 0.0, szz = 0.0, szv = 0.0, n = 0.0;
      for (std::size_t i = 0; i < s_.x.size(); ++i) {
        if (s_.is_rigid(i)) continue;
        const double z = s_.x[i].z() - z_offset_;
        if (z < mg * lz || z > (1.0 - mg) * lz) continue;
        sz += z;
        sv += s_.v[i].x();
        szz += z * z;
        szv += z * s_.v[i].x();
        n += 1.0;
      }
      q.gdot_eff = n > 1.0 ? (szv - sz * sv / n) / (szz - sz * sz / n) : kNaN;
      q.phi_bulk = bulk_volume_fraction(geo_, sp_, mg);
      const double sigma =
          0.5 * (q.sigma[0] + q.sigma_effects[0] + q.sigma[1] + q.sigma_effects[1]);
      q.eta_r = sigma / (d_.eta * q.gdot_eff);
    }
  }
  if (sp_.size() > 0) {
    q.min_gap = min_surface_gap(geo_, sp_, snl_->pairs());
  }
  return q;
}

}  // namespace sphlub
