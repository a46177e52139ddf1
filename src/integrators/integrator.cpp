#include "integrators/integrator.hpp"

#include <cmath>
#include <limits>
#include <fmt/format.h>

#include "core/error.hpp"

namespace sphlub {

namespace {

double sq_norm(const std::vector<Vec3>& a) {
  double s = 0.0;
  for (const Vec3& x : a) s += x.squaredNorm();
  return s;
}
double sq_diff(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]).squaredNorm();
  return s;
}

double kinetic(const Spheres& s) {
  double e = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i)
    e += 0.5 * s.mass[i] * s.v[i].squaredNorm() + 0.5 * s.inertia[i] * s.omega[i].squaredNorm();
  return e;
}

// Adds w times component b into a.
void add_scaled(ForceComponent& a, const ForceComponent& b, double w) {
  for (std::size_t i = 0; i < a.force.size(); ++i) {
    a.force[i] += w * b.force[i];
    a.torque[i] += w * b.torque[i];
  }
  a.wall_force[0] += w * b.wall_force[0];
  a.wall_force[1] += w * b.wall_force[1];
  a.virial += w * b.virial;
}

void check_state(const Geometry& geo, const Spheres& s) {
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!s.x[i].allFinite() || !s.v[i].allFinite() || !s.omega[i].allFinite()) {
      throw SimulationError(fmt::format("sphere {} has a non-finite position or velocity", i));
    }
    if (geo.walls.enabled && (s.x[i].z() < 0.0 || s.x[i].z() > geo.box.length.z())) {
      throw SimulationError(fmt::format(
          "sphere {} left the channel (z = {:.6g}, walls at 0 and {:.6g})", i, s.x[i].z(),
          geo.box.length.z()));
    }
  }
}

}  // namespace

void Integrator::evaluate_all(const Geometry& geo, const Spheres& s, ForceField& ff,
                              const std::vector<IndexPair>& pairs) {
  ff.components.resize(ff.effects.size());
  for (std::size_t k = 0; k < ff.effects.size(); ++k) {
    ff.components[k].name = std::string(ff.effects[k]->type());
    ff.components[k].reset(s.size());
    ff.effects[k]->compute(geo, s, pairs, ff.components[k]);
  }
}

StepStats Integrator::step(const Geometry& geo, Spheres& s, ForceField& ff, VerletList& nl,
                           double dt) {
  if (ff.components.size() != ff.effects.size()) evaluate_all(geo, s, ff, nl.pairs());
  StepStats st = p_.type == "explicit" ? step_explicit(geo, s, ff, nl, dt)
                                       : step_splitting(geo, s, ff, nl, dt);
  check_state(geo, s);
  return st;
}

long Integrator::run_sweeps(const Geometry& geo, Spheres& s, ForceField& ff, double dt, long n,
                            const std::vector<Vec3>& v0, const std::vector<Vec3>& w0) {
  s.v = v0;
  s.omega = w0;
  scratch_.resize(ff.effects.size());
  for (std::size_t k = 0; k < ff.effects.size(); ++k) {
    if (!ff.effects[k]->implicit()) continue;
    scratch_[k].name = std::string(ff.effects[k]->type());
    scratch_[k].reset(s.size());
  }
  const double dt_sub = dt / static_cast<double>(n);
  for (long sweep = 0; sweep < n; ++sweep) {
    // the explicit (conservative) forces enter in equal parts before each sweep, so that the
    // sweeps integrate m dv/dt = F - R v (not a kick followed by a pure decay)
    if (!kick_f_.empty()) {
      for (std::size_t i = 0; i < s.size(); ++i) {
        s.v[i] += (dt_sub / s.mass[i]) * kick_f_[i];
        s.omega[i] += (dt_sub / s.inertia[i]) * kick_t_[i];
      }
    }
    const double e_before = kinetic(s);
    for (std::size_t k = 0; k < ff.effects.size(); ++k) {
      if (!ff.effects[k]->implicit()) continue;
      static_cast<const ImplicitPairEffect&>(*ff.effects[k]).sweep(geo, s, dt_sub, dt, scratch_[k]);
    }
    if (e_before > 0.0) energy_gain_ = std::max(energy_gain_, (kinetic(s) - e_before) / e_before);
  }
  return n;
}

double Integrator::substep_limit(const Geometry& geo, const Spheres& s, const ForceField& ff,
                                 const std::vector<IndexPair>& pairs) const {
  // For each pair within a conservative effect's range: with stiffness k, normal resistance zeta
  // and reduced mass m_r, the kick-implicit-drift update of the gap is stable for
  // h^2 k / (m_r + h zeta) < 4; we keep it below c^2 (c = substep_safety), i.e.
  // h = [c^2 zeta + sqrt(c^4 zeta^2 + 4 c^2 k m_r)] / (2k): c sqrt(m_r/k) when inertia dominates,
  // c^2 zeta / k when the lubrication damping does.
  double cons_cut = 0.0, any_cut = 0.0;
  for (const auto& e : ff.effects) {
    if (!e->implicit()) cons_cut = std::max(cons_cut, e->gap_cutoff());
    any_cut = std::max(any_cut, e->gap_cutoff());
  }
  const double c2 = p_.substep_safety * p_.substep_safety;
  // a pair may close at most this fraction of its gap in one sub-step (with the approach
  // velocity after the implicit damping, |v_n| / (1 + h zeta/m_r)): keeps large steps from
  // jumping over the near field
  const double cgap = 0.25 * p_.substep_safety;
  double h_min = std::numeric_limits<double>::infinity();
  auto consider = [&](double gap, double m_r, double v_close, IndexPair p, bool wall) {
    double k = 0.0, zeta = 0.0;
    for (const auto& e : ff.effects) {
      if (e->implicit()) {
        zeta += static_cast<const ImplicitPairEffect&>(*e).normal_resistance(geo, s, p, wall);
      } else if (gap < e->gap_cutoff()) {
        k += e->pair_stiffness(gap);
      }
    }
    if (k > 0.0) {
      h_min = std::min(h_min, (c2 * zeta + std::sqrt(c2 * c2 * zeta * zeta + 4.0 * c2 * k * m_r)) / (2.0 * k));
    }
    const double g = std::max(gap, 1e-8);
    const double excess = v_close - cgap * g * zeta / m_r;
    if (v_close > 0.0 && excess > 0.0) h_min = std::min(h_min, cgap * g / excess);
  };
  for (const IndexPair& p : pairs) {
    const Vec3 d = geo.box.min_image(s.x[p.i] - s.x[p.j]);
    const double r = d.norm();
    const double gap = r - s.radius[p.i] - s.radius[p.j];
    if (!(gap < any_cut) || r == 0.0) continue;
    const double v_close = -(s.v[p.i] - s.v[p.j]).dot(d) / r;
    consider(gap, s.mass[p.i] * s.mass[p.j] / (s.mass[p.i] + s.mass[p.j]), v_close, p, false);
  }
  if (geo.walls.enabled) {
    for (std::size_t i = 0; i < s.size(); ++i) {
      for (int side = 0; side < 2; ++side) {
        const double gap = geo.wall_gap(s.x[i], s.radius[i], side);
        if (!(gap < any_cut)) continue;
        const double v_close = side == 0 ? -s.v[i].z() : s.v[i].z();
        consider(gap, s.mass[i], v_close, IndexPair{static_cast<std::int32_t>(i), side}, true);
      }
    }
  }
  return h_min;
}

void Integrator::implicit_update(const Geometry& geo, Spheres& s, ForceField& ff, double h,
                                 double weight, std::vector<ForceComponent>& mean, StepStats& st) {
  const bool rot = ff.uses_rotation();
  for (auto& e : ff.effects) {
    if (!e->implicit()) continue;
    static_cast<ImplicitPairEffect&>(*e).prepare(geo, s, *pairs_);
  }
  v0_ = s.v;
  w0_ = s.omega;
  energy_gain_ = -1.0;
  long nsw = n_sweep_;
  st.sweeps += run_sweeps(geo, s, ff, h, nsw, v0_, w0_);
  v1_ = s.v;
  w1_ = s.omega;
  best_ = scratch_;
  auto rel_change = [&]() {
    double num = sq_diff(s.v, v1_), den = sq_norm(v1_);
    if (rot) {
      num += sq_diff(s.omega, w1_);
      den += sq_norm(w1_);
    }
    if (den == 0.0) return num == 0.0 ? 0.0 : 1.0;
    return std::sqrt(num / den);
  };
  bool decreased = false;
  if (nsw > 1) {
    st.sweeps += run_sweeps(geo, s, ff, h, nsw / 2, v0_, w0_);
    st.sweep_error = rel_change();
    if (st.sweep_error < p_.sweep_tol) decreased = true;  // keep the N result, use N/2 next
  }
  if (!decreased) {
    while (nsw < p_.max_sweeps) {
      st.sweeps += run_sweeps(geo, s, ff, h, 2 * nsw, v0_, w0_);
      st.sweep_error = rel_change();
      v1_ = s.v;
      w1_ = s.omega;
      best_ = scratch_;
      nsw *= 2;
      if (st.sweep_error <= p_.sweep_tol) break;
    }
  }
  s.v = v1_;
  s.omega = w1_;
  n_sweep_ = decreased ? nsw / 2 : nsw;
  st.implicit_energy_gain = std::max(st.implicit_energy_gain, energy_gain_);
  for (std::size_t k = 0; k < ff.effects.size(); ++k) {
    if (!ff.effects[k]->implicit()) continue;
    add_scaled(mean[k], best_[k], weight);
    mean[k].pair_count = best_[k].pair_count;
    mean[k].wall_count = best_[k].wall_count;
  }
}

StepStats Integrator::step_splitting(const Geometry& geo, Spheres& s, ForceField& ff,
                                     VerletList& nl, double dt) {
  // Per sub-step h: N_sweep sweeps of h/N_sweep, each = kick by the conservative forces
  //   F(x) (held over the sub-step) + one pairwise implicit pass, so that a pair driven by a
  //   force relaxes to F/zeta in the overdamped limit; then drift x += h v and forces at the new
  //   positions.
  StepStats st;
  const std::size_t n = s.size();
  std::vector<std::size_t> cons;
  for (std::size_t k = 0; k < ff.effects.size(); ++k)
    if (!ff.effects[k]->implicit()) cons.push_back(k);
  auto eval_cons = [&]() {
    cons_now_.resize(ff.effects.size());
    for (std::size_t k : cons) {
      cons_now_[k].name = std::string(ff.effects[k]->type());
      cons_now_[k].reset(n);
      ff.effects[k]->compute(geo, s, nl.pairs(), cons_now_[k]);
    }
  };
  if (!cons.empty() && (!have_conservative_forces_ || cons_now_.size() != ff.effects.size() ||
                        cons_now_[cons.front()].force.size() != n)) {
    eval_cons();
    have_conservative_forces_ = true;
  }
  std::vector<ForceComponent> mean(ff.effects.size());
  for (std::size_t k = 0; k < ff.effects.size(); ++k) {
    mean[k].name = std::string(ff.effects[k]->type());
    mean[k].reset(n);
  }
  // sub-steps chosen afresh from the current state before each one (the gaps change inside dt)
  double t = 0.0;
  long nsub = 0;
  while (t < dt * (1.0 - 1e-12)) {
    const double remaining = dt - t;
    const long left = p_.max_substeps - nsub;
    double h = std::min(remaining, substep_limit(geo, s, ff, nl.pairs()));
    if (left <= 1 || h < remaining / static_cast<double>(left)) {
      if (h < remaining / static_cast<double>(std::max(1L, left))) st.substeps_capped = true;
      h = std::max(h, remaining / static_cast<double>(std::max(1L, left)));
    }
    if (remaining - h < 1e-9 * dt) h = remaining;
    const double weight = h / dt;
    ++nsub;
    t += h;
    for (std::size_t k : cons) {
      add_scaled(mean[k], cons_now_[k], weight);
      mean[k].pair_count = cons_now_[k].pair_count;
      mean[k].wall_count = cons_now_[k].wall_count;
    }
    kick_f_.assign(cons.empty() ? 0 : n, Vec3::Zero());
    kick_t_.assign(cons.empty() ? 0 : n, Vec3::Zero());
    for (std::size_t i = 0; i < kick_f_.size(); ++i) {
      for (std::size_t k : cons) {
        kick_f_[i] += cons_now_[k].force[i];
        kick_t_[i] += cons_now_[k].torque[i];
      }
    }
    if (ff.has_implicit()) {
      pairs_ = &nl.pairs();
      implicit_update(geo, s, ff, h, weight, mean, st);
    } else {
      for (std::size_t i = 0; i < kick_f_.size(); ++i) {
        s.v[i] += (h / s.mass[i]) * kick_f_[i];
        s.omega[i] += (h / s.inertia[i]) * kick_t_[i];
      }
    }
    for (std::size_t i = 0; i < n; ++i) s.x[i] = geo.box.wrap(s.x[i] + h * s.v[i]);
    if (!cons.empty()) eval_cons();
  }
  st.substeps = nsub;
  for (std::size_t k = 0; k < ff.effects.size(); ++k) ff.components[k] = std::move(mean[k]);
  nl.update(geo.box, s.x);
  return st;
}

StepStats Integrator::step_explicit(const Geometry& geo, Spheres& s, ForceField& ff,
                                    VerletList& nl, double dt) {
  StepStats st;
  evaluate_all(geo, s, ff, nl.pairs());
  for (std::size_t i = 0; i < s.size(); ++i) {
    Vec3 f = Vec3::Zero(), t = Vec3::Zero();
    for (const ForceComponent& c : ff.components) {
      f += c.force[i];
      t += c.torque[i];
    }
    s.v[i] += (dt / s.mass[i]) * f;
    s.omega[i] += (dt / s.inertia[i]) * t;
    s.x[i] = geo.box.wrap(s.x[i] + dt * s.v[i]);
  }
  nl.update(geo.box, s.x);
  return st;
}

}  // namespace sphlub
