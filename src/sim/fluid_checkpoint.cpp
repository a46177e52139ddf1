// FluidRun's part of a checkpoint (sim/checkpoint.hpp): every particle's state with the
// accelerations of the last force pass (velocity Verlet's next half kick needs them), the fluid
// neighbour list's build positions, the spheres and the integrator's sweep count, and what the
// run loop has accumulated (samples, profiles, gap samples, warnings). The run is rebuilt from
// the checkpoint's scene first (lattice, carving, time step: deterministic), then this state
// replaces the initial one; its sizes are checked against that build.
#include <fmt/format.h>

#include <cmath>

#include "core/error.hpp"
#include "io/hdf5_file.hpp"
#include "sim/checkpoint.hpp"
#include "sim/fluid_run.hpp"
#include "sim/fluid_solver.hpp"

namespace sphlub {

namespace {

// The scalar columns of a FluidSample (the arrays are stored beside them).
struct Column {
  const char* name;
  double FluidSample::*member;
};
const Column kColumns[] = {
    {"time", &FluidSample::time},
    {"kinetic", &FluidSample::kinetic},
    {"kinetic_analytic", &FluidSample::kinetic_analytic},
    {"density_dev", &FluidSample::density_dev},
    {"density_dev_p99", &FluidSample::density_dev_p99},
    {"density_dev_sphere_dist", &FluidSample::density_dev_sphere_dist},
    {"density_dev_wall_dist", &FluidSample::density_dev_wall_dist},
    {"sigma_analytic", &FluidSample::sigma_analytic},
    {"max_speed", &FluidSample::max_speed},
    {"gdot_eff", &FluidSample::gdot_eff},
    {"eta_r", &FluidSample::eta_r},
    {"min_gap", &FluidSample::min_gap},
    {"phi_bulk", &FluidSample::phi_bulk},
};

std::vector<double> vec3_flat(const Vec3* v, std::size_t n) {
  std::vector<double> out;
  for (std::size_t i = 0; i < n; ++i) out.insert(out.end(), {v[i].x(), v[i].y(), v[i].z()});
  return out;
}

// A whole number in [0, max] stored as a double.
long count_of(const h5::File& f, const std::string& object, double v, double max = 1e15) {
  if (!(v >= 0.0 && v <= max && v == std::floor(v)))
    throw InputError(
        f.path(), object,
        fmt::format("{} is not a count (a whole number in [0, {:g}])", format_number(v), max));
  return static_cast<long>(v);
}

void expect_size(const h5::File& f, const std::string& object, std::size_t got, std::size_t want) {
  if (got != want)
    throw InputError(f.path(), object,
                     fmt::format("holds {} values, the checkpoint's scene needs {}: the state and "
                                 "the scene text do not belong together",
                                 got, want));
}

}  // namespace

void FluidRun::save(h5::File& f) const {
  const std::string g = "/fluid";
  f.make_group(g);
  f.write(g + "/x", s_.x);
  f.write(g + "/v", s_.v);
  f.write(g + "/d", s_.d, {s_.d.size()});
  f.write(g + "/p", s_.p, {s_.p.size()});
  f.write(g + "/acc", acc_);
  f.write(g + "/wall_force", vec3_flat(s_.wall_force, 2), {2, 3});
  f.write(g + "/body_force", s_.body_force);
  f.write(g + "/body_torque", s_.body_torque);
  std::vector<double> bodies;
  for (const FluidBody& b : s_.bodies)
    bodies.insert(bodies.end(), {b.x.x(), b.x.y(), b.x.z(), b.v.x(), b.v.y(), b.v.z(), b.w.x(),
                                 b.w.y(), b.w.z(), b.a});
  f.write(g + "/bodies", bodies, {s_.bodies.size(), 10});
  f.write(g + "/neighbor_build_x",
          solver_->visit([](auto& sph) { return sph.neighbor_build_positions(); }));
  if (sp_.size() > 0) {
    write_spheres(f, sp_);
    if (integ_) f.write_attr("/clock", "sweep_count", static_cast<double>(integ_->sweep_count()));
  }

  // the run loop's state
  const std::string r = "/run";
  f.make_group(r);
  f.write_attr(r, "started", loop_started() ? 1.0 : 0.0);
  f.write_attr(r, "k", static_cast<double>(loop_steps()));
  f.write_attr(r, "next_profile", static_cast<double>(rs_.next_profile));
  f.write_attr(r, "gap_pairs_seen", static_cast<double>(rs_.gap_pairs_seen));
  const RunWarnings& w = rs_.res.warnings;
  f.write_attr(r, "warn_unconverged", static_cast<double>(w.unconverged_sweeps));
  f.write_attr(r, "warn_capped", static_cast<double>(w.substeps_capped));
  f.write_attr(r, "warn_redone", static_cast<double>(w.substeps_redone));
  f.write_attr(r, "warn_gap_floor", static_cast<double>(w.gap_below_floor));
  const std::vector<FluidSample>& ss = rs_.res.series;
  const std::size_t m = ss.size(), ne = ff_.effects.size();
  std::vector<double> step, sig, sig_eff, by_eff, vir;
  for (const FluidSample& q : ss) {
    step.push_back(static_cast<double>(q.step));
    sig.insert(sig.end(), {q.sigma[0], q.sigma[1]});
    sig_eff.insert(sig_eff.end(), {q.sigma_effects[0], q.sigma_effects[1]});
    for (std::size_t c = 0; c < ne; ++c) {
      by_eff.push_back(c < q.sigma_by_effect.size() ? q.sigma_by_effect[c] : 0.0);
      vir.push_back(c < q.virial_xz_by_effect.size() ? q.virial_xz_by_effect[c] : 0.0);
    }
  }
  const std::string s = r + "/series/";
  f.write(s + "step", step, {m});
  for (const Column& c : kColumns) {
    std::vector<double> col;
    for (const FluidSample& q : ss) col.push_back(q.*c.member);
    f.write(s + c.name, col, {m});
  }
  f.write(s + "sigma", sig, {m, 2});
  f.write(s + "sigma_effects", sig_eff, {m, 2});
  f.write(s + "sigma_by_effect", by_eff, {m, ne});
  f.write(s + "virial_xz_by_effect", vir, {m, ne});
  f.write_attr(s + "sigma", "has_by_effect",
               ss.empty() || !ss.front().sigma_by_effect.empty() ? 1.0 : 0.0);
  // profiles, concatenated
  std::vector<double> pt, layers, coord, value, analytic;
  std::vector<std::int64_t> count;
  for (const FluidProfile& p : rs_.res.profiles) {
    pt.push_back(p.time);
    layers.push_back(static_cast<double>(p.coord.size()));
    coord.insert(coord.end(), p.coord.begin(), p.coord.end());
    value.insert(value.end(), p.value.begin(), p.value.end());
    analytic.insert(analytic.end(), p.analytic.begin(), p.analytic.end());
    count.insert(count.end(), p.count.begin(), p.count.end());
  }
  const std::string pg = r + "/profiles/";
  f.write(pg + "time", pt, {pt.size()});
  f.write(pg + "layers", layers, {layers.size()});
  f.write(pg + "coord", coord, {coord.size()});
  f.write(pg + "value", value, {value.size()});
  f.write(pg + "analytic", analytic, {analytic.size()});
  f.write(pg + "count", count, {count.size()});
  const auto& gs = rs_.res.gap_samples;
  std::vector<double> gap;
  for (const GapSample& x : gs) gap.insert(gap.end(), {x.s, x.v_n, x.gdot_loc});
  f.write(r + "/gap_samples", gap, {gs.size(), 3});
}

void FluidRun::load(const h5::File& f) {
  const std::string& path = f.path();
  const std::string g = "/fluid";
  const std::size_t n = s_.x.size();
  std::vector<Vec3> x = f.read_vec3(g + "/x"), v = f.read_vec3(g + "/v"),
                    acc = f.read_vec3(g + "/acc"), nbx = f.read_vec3(g + "/neighbor_build_x");
  std::vector<double> d = f.read_double(g + "/d"), p = f.read_double(g + "/p");
  expect_size(f, g + "/x", x.size(), n);
  expect_size(f, g + "/v", v.size(), n);
  expect_size(f, g + "/acc", acc.size(), n);
  expect_size(f, g + "/neighbor_build_x", nbx.size(), n);
  expect_size(f, g + "/d", d.size(), n);
  expect_size(f, g + "/p", p.size(), n);
  const Box& box = box_;
  for (std::size_t i = 0; i < n; ++i) {
    if (!x[i].allFinite() || !v[i].allFinite() || !acc[i].allFinite() || !nbx[i].allFinite() ||
        !std::isfinite(d[i]) || !std::isfinite(p[i]))
      throw InputError(path, fmt::format("{} (particle {})", g, i),
                       "a non-finite position, velocity, acceleration, density or pressure");
    for (int k = 0; k < 3; ++k)
      if (box.periodic[k] && !(x[i][k] >= 0.0 && x[i][k] < box.length[k]))
        throw InputError(path, fmt::format("{}/x (particle {})", g, i),
                         fmt::format("position {:.6g} along {} lies outside the solver's box "
                                     "(length {:.6g})",
                                     x[i][k], "xyz"[k], box.length[k]));
  }
  const std::vector<double> wf = f.read_double(g + "/wall_force");
  expect_size(f, g + "/wall_force", wf.size(), 6);
  std::vector<Vec3> bf = f.read_vec3(g + "/body_force"), bt = f.read_vec3(g + "/body_torque");
  expect_size(f, g + "/body_force", bf.size(), s_.body_force.size());
  expect_size(f, g + "/body_torque", bt.size(), s_.body_torque.size());
  const std::vector<double> bodies = f.read_double(g + "/bodies");
  expect_size(f, g + "/bodies", bodies.size(), 10 * s_.bodies.size());
  if (sp_.size() > 0) {
    Spheres sp = read_spheres(f);
    if (sp.size() != sp_.size())
      throw InputError(path, "/spheres",
                       fmt::format("holds {} spheres; the checkpoint's scene has {}: the sphere "
                                   "data and the scene text do not belong together",
                                   sp.size(), sp_.size()));
    check_spheres(path, scene_, sp, d_.rho);
    sp_ = std::move(sp);
  }
  s_.x = std::move(x);
  s_.v = std::move(v);
  s_.d = std::move(d);
  s_.p = std::move(p);
  acc_ = std::move(acc);
  for (int w = 0; w < 2; ++w) s_.wall_force[w] = Vec3(wf[3 * w], wf[3 * w + 1], wf[3 * w + 2]);
  s_.body_force = std::move(bf);
  s_.body_torque = std::move(bt);
  for (std::size_t k = 0; k < s_.bodies.size(); ++k) {
    const double* b = &bodies[10 * k];
    s_.bodies[k] =
        FluidBody{Vec3(b[0], b[1], b[2]), Vec3(b[3], b[4], b[5]), Vec3(b[6], b[7], b[8]), b[9]};
  }
  solver_->visit([&](auto& sph) { sph.restore_neighbors(nbx); });
  if (sp_.size() > 0 && snl_) {
    snl_->update(geo_.box, sp_.x, true);
    Integrator::evaluate_all(geo_, sp_, ff_, snl_->pairs());
    integ_->set_sweep_count(read_sweep_count(f, path, scene_.integrator));
  }

  // the run loop's state
  const std::string r = "/run";
  auto count = [&](const char* name) {
    return count_of(f, r + "/" + name, f.read_attr_double(r, name));
  };
  const bool started = f.read_attr_double(r, "started") != 0.0;
  const long k = count("k");
  if (k != step_count_)
    throw InputError(
        path, r,
        fmt::format("the run state is at step {} but the clock at step {}", k, step_count_));
  rs_ = FluidRunState();
  rs_.next_profile = count("next_profile");
  rs_.gap_pairs_seen = static_cast<std::size_t>(count("gap_pairs_seen"));
  RunWarnings& w = rs_.res.warnings;
  w.unconverged_sweeps = count("warn_unconverged");
  w.substeps_capped = count("warn_capped");
  w.substeps_redone = count("warn_redone");
  w.gap_below_floor = count("warn_gap_floor");
  const std::string s = r + "/series/";
  const std::vector<double> step = f.read_double(s + "step");
  const std::size_t m = step.size(), ne = ff_.effects.size();
  std::vector<FluidSample> ss(m);
  for (std::size_t q = 0; q < m; ++q)
    ss[q].step = count_of(f, s + "step", step[q], static_cast<double>(d_.steps));
  for (const Column& c : kColumns) {
    const std::vector<double> col = f.read_double(s + c.name);
    expect_size(f, s + c.name, col.size(), m);
    for (std::size_t q = 0; q < m; ++q) ss[q].*c.member = col[q];
  }
  const std::vector<double> sig = f.read_double(s + "sigma"),
                            sig_eff = f.read_double(s + "sigma_effects"),
                            by_eff = f.read_double(s + "sigma_by_effect"),
                            vir = f.read_double(s + "virial_xz_by_effect");
  expect_size(f, s + "sigma", sig.size(), 2 * m);
  expect_size(f, s + "sigma_effects", sig_eff.size(), 2 * m);
  expect_size(f, s + "sigma_by_effect", by_eff.size(), ne * m);
  expect_size(f, s + "virial_xz_by_effect", vir.size(), ne * m);
  const bool has_by_effect = f.read_attr_double(s + "sigma", "has_by_effect") != 0.0;
  for (std::size_t q = 0; q < m; ++q) {
    FluidSample& x = ss[q];
    x.sigma[0] = sig[2 * q];
    x.sigma[1] = sig[2 * q + 1];
    x.sigma_effects[0] = sig_eff[2 * q];
    x.sigma_effects[1] = sig_eff[2 * q + 1];
    if (has_by_effect)
      for (std::size_t c = 0; c < ne; ++c) {
        x.sigma_by_effect.push_back(by_eff[q * ne + c]);
        x.virial_xz_by_effect.push_back(vir[q * ne + c]);
      }
  }
  rs_.res.series = std::move(ss);
  const std::string pg = r + "/profiles/";
  const std::vector<double> pt = f.read_double(pg + "time"), layers = f.read_double(pg + "layers"),
                            coord = f.read_double(pg + "coord"),
                            value = f.read_double(pg + "value"),
                            analytic = f.read_double(pg + "analytic");
  const std::vector<std::int64_t> cnt = f.read_int(pg + "count");
  expect_size(f, pg + "layers", layers.size(), pt.size());
  const FluidProfile shape = profile();  // the coordinate and quantity of this scene's profiles
  std::size_t at = 0;
  for (std::size_t q = 0; q < pt.size(); ++q) {
    const std::size_t nl = static_cast<std::size_t>(count_of(f, pg + "layers", layers[q], 1e9));
    if (nl != shape.coord.size() || at + nl > coord.size() || at + nl > value.size() ||
        at + nl > analytic.size() || at + nl > cnt.size())
      throw InputError(path, pg + "layers", "the profile arrays do not match the scene's layers");
    FluidProfile p;
    p.time = pt[q];
    p.coordinate = shape.coordinate;
    p.quantity = shape.quantity;
    p.coord.assign(coord.begin() + static_cast<long>(at),
                   coord.begin() + static_cast<long>(at + nl));
    p.value.assign(value.begin() + static_cast<long>(at),
                   value.begin() + static_cast<long>(at + nl));
    p.analytic.assign(analytic.begin() + static_cast<long>(at),
                      analytic.begin() + static_cast<long>(at + nl));
    p.count.assign(cnt.begin() + static_cast<long>(at), cnt.begin() + static_cast<long>(at + nl));
    rs_.res.profiles.push_back(std::move(p));
    at += nl;
  }
  std::vector<std::size_t> dims;
  const std::vector<double> gap = f.read_double(r + "/gap_samples", &dims);
  if (gap.size() % 3 != 0)
    throw InputError(path, r + "/gap_samples", "not rows of (s, v_n, gdot_loc)");
  for (std::size_t q = 0; q + 2 < gap.size(); q += 3)
    rs_.res.gap_samples.push_back({gap[q], gap[q + 1], gap[q + 2]});
  set_clock(step_count_, time_, started, k);
}

}  // namespace sphlub
