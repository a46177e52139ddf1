#include "sim/checkpoint.hpp"

#include <filesystem>
#include <sstream>

#include <fmt/format.h>

#include <cmath>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "io/file_seal.hpp"
#include "io/hdf5_file.hpp"
#include "io/output_files.hpp"
#include "setup/build_spheres.hpp"
#include "setup/packing.hpp"
#include "sim/fluid_run.hpp"

namespace sphlub {

namespace {

constexpr const char* kFormat = "sphlub checkpoint 2";  // 2: fixed-length string attributes

std::vector<double> flat(const std::vector<Mat3>& m) {
  std::vector<double> out;
  for (const Mat3& a : m)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) out.push_back(a(r, c));
  return out;
}

// A stored array of 3x3 tensors (row-major, 9 values each).
std::vector<Mat3> read_tensors(const h5::File& f, const std::string& dataset) {
  const std::vector<double> v = f.read_double(dataset);
  if (v.size() % 9 != 0)
    throw InputError(f.path(), dataset,
                     fmt::format("holds {} values, not a whole number of 3x3 tensors", v.size()));
  std::vector<Mat3> out(v.size() / 9);
  for (std::size_t k = 0; k < out.size(); ++k)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) out[k](r, c) = v[9 * k + 3 * r + c];
  return out;
}

std::vector<double> vec(const Vec3& v) {
  return {v.x(), v.y(), v.z()};
}
// A stored 3-vector.
Vec3 read_vector(const h5::File& f, const std::string& dataset) {
  const std::vector<double> v = f.read_double(dataset);
  if (v.size() != 3)
    throw InputError(f.path(), dataset, fmt::format("holds {} values, not a 3-vector", v.size()));
  return Vec3(v[0], v[1], v[2]);
}

template <class T, class F>
std::vector<double> column(const std::vector<T>& rows, F get) {
  std::vector<double> out;
  out.reserve(rows.size());
  for (const T& r : rows) out.push_back(get(r));
  return out;
}

}  // namespace

void write_spheres(h5::File& f, const Spheres& s) {
  f.write("/spheres/x", s.x);
  f.write("/spheres/v", s.v);
  f.write("/spheres/omega", s.omega);
  f.write("/spheres/radius", s.radius, {s.size()});
  f.write("/spheres/mass", s.mass, {s.size()});
  f.write("/spheres/inertia", s.inertia, {s.size()});
  std::vector<std::int64_t> img;
  for (const auto& a : s.image) img.insert(img.end(), {a[0], a[1], a[2]});
  f.write("/spheres/image", img, {s.image.size(), 3});
  std::vector<double> q;
  for (const auto& a : s.orientation) q.insert(q.end(), a.begin(), a.end());
  f.write("/spheres/orientation", q, {s.orientation.size(), 4});
}

Spheres read_spheres(const h5::File& f) {
  Spheres s;
  s.x = f.read_vec3("/spheres/x");
  s.v = f.read_vec3("/spheres/v");
  s.omega = f.read_vec3("/spheres/omega");
  s.radius = f.read_double("/spheres/radius");
  s.mass = f.read_double("/spheres/mass");
  s.inertia = f.read_double("/spheres/inertia");
  const std::vector<std::int64_t> img = f.read_int("/spheres/image");
  s.image.resize(img.size() / 3);
  for (std::size_t i = 0; i < s.image.size(); ++i)
    for (int k = 0; k < 3; ++k) s.image[i][k] = static_cast<std::int32_t>(img[3 * i + k]);
  const std::vector<double> q = f.read_double("/spheres/orientation");
  s.orientation.resize(q.size() / 4);
  for (std::size_t i = 0; i < s.orientation.size(); ++i)
    for (int k = 0; k < 4; ++k) s.orientation[i][k] = q[4 * i + k];
  const std::size_t n = s.x.size();
  if (s.orientation.size() != n) throw InputError(f.path(), "/spheres", "orientation length");
  if (s.v.size() != n || s.omega.size() != n || s.radius.size() != n || s.mass.size() != n ||
      s.inertia.size() != n || s.image.size() != n)
    throw InputError(f.path(), "/spheres", "sphere arrays differ in length");
  return s;
}

namespace {

void write_series(h5::File& f, const std::vector<Sample>& ss, std::size_t nc) {
  const std::string g = "/run/series/";
  f.write(g + "step", column(ss, [](const Sample& s) { return static_cast<double>(s.step); }),
          {ss.size()});
  f.write(g + "strain", column(ss, [](const Sample& s) { return s.strain; }), {ss.size()});
  f.write(g + "time", column(ss, [](const Sample& s) { return s.time; }), {ss.size()});
  f.write(g + "sigma_particles", column(ss, [](const Sample& s) { return s.sigma_particles; }),
          {ss.size()});
  f.write(g + "gdot_eff", column(ss, [](const Sample& s) { return s.gdot_eff; }), {ss.size()});
  f.write(g + "min_gap", column(ss, [](const Sample& s) { return s.min_gap; }), {ss.size()});
  f.write(g + "sweeps", column(ss, [](const Sample& s) { return s.sweeps; }), {ss.size()});
  f.write(g + "substeps", column(ss, [](const Sample& s) { return s.substeps; }), {ss.size()});
  f.write(g + "kinetic", column(ss, [](const Sample& s) { return s.kinetic; }), {ss.size()});
  std::vector<double> sig;
  for (const Sample& s : ss)
    for (std::size_t c = 0; c < nc; ++c) sig.push_back(c < s.sigma.size() ? s.sigma[c] : 0.0);
  f.write(g + "sigma", sig, {ss.size(), nc});
}

std::vector<Sample> read_series(const h5::File& f, std::size_t nc) {
  const std::string g = "/run/series/";
  const auto step = f.read_double(g + "step"), strain = f.read_double(g + "strain"),
             time = f.read_double(g + "time"), sp = f.read_double(g + "sigma_particles"),
             gd = f.read_double(g + "gdot_eff"), mg = f.read_double(g + "min_gap"),
             sw = f.read_double(g + "sweeps"), su = f.read_double(g + "substeps"),
             ke = f.read_double(g + "kinetic"), sig = f.read_double(g + "sigma");
  const std::size_t m = step.size();
  for (const auto* col : {&strain, &time, &sp, &gd, &mg, &sw, &su, &ke})
    if (col->size() != m)
      throw InputError(f.path(), "/run/series", "the sample series differ in length");
  if (sig.size() != m * nc)
    throw InputError(
        f.path(), "/run/series/sigma",
        fmt::format("holds {} values, expected {} samples x {} components", sig.size(), m, nc));
  std::vector<Sample> out(m);
  for (std::size_t q = 0; q < out.size(); ++q) {
    Sample& s = out[q];
    s.step = static_cast<long>(step[q]);
    s.strain = strain[q];
    s.time = time[q];
    s.sigma_particles = sp[q];
    s.gdot_eff = gd[q];
    s.min_gap = mg[q];
    s.sweeps = sw[q];
    s.substeps = su[q];
    s.kinetic = ke[q];
    s.sigma.assign(sig.begin() + static_cast<long>(q * nc),
                   sig.begin() + static_cast<long>((q + 1) * nc));
  }
  return out;
}

void write_run_state(h5::File& f, const RunState& rs, bool started, long k) {
  const std::string g = "/run";
  f.make_group(g);
  f.write_attr(g, "started", started ? 1.0 : 0.0);
  f.write_attr(g, "k", static_cast<double>(k));
  f.write_attr(g, "wall_impulse_abs", rs.wall_impulse_abs);
  f.write_attr(g, "sweeps_acc", rs.sweeps_acc);
  f.write_attr(g, "subs_acc", rs.subs_acc);
  f.write_attr(g, "acc_n", static_cast<double>(rs.acc_n));
  f.write_attr(g, "stress_n", static_cast<double>(rs.stress_n));
  f.write_attr(g, "gap_pairs_seen", static_cast<double>(rs.gap_pairs_seen));
  f.write_attr(g, "fits", static_cast<double>(rs.fits));
  f.write(g + "/p0", vec(rs.p0), {3});
  f.write(g + "/wall_impulse", vec(rs.wall_impulse), {3});
  f.write(g + "/sig_acc", rs.sig_acc, {rs.sig_acc.size()});
  f.write(g + "/stress_acc", flat(rs.stress_acc), {rs.stress_acc.size(), 9});
  f.write(g + "/vx_sum", rs.vx_sum, {rs.vx_sum.size()});
  const RunResult& r = rs.res;
  std::string comps;
  for (const std::string& c : r.components) comps += c + "\n";
  f.write_string(g + "/components", comps);
  f.write_attr(g, "min_gap", r.min_gap);
  f.write_attr(g, "max_sweeps_used", static_cast<double>(r.max_sweeps_used));
  f.write_attr(g, "max_substeps_used", static_cast<double>(r.max_substeps_used));
  f.write_attr(g, "warn_unconverged", static_cast<double>(r.warnings.unconverged_sweeps));
  f.write_attr(g, "warn_capped", static_cast<double>(r.warnings.substeps_capped));
  f.write_attr(g, "warn_redone", static_cast<double>(r.warnings.substeps_redone));
  f.write_attr(g, "warn_gap_floor", static_cast<double>(r.warnings.gap_below_floor));
  f.write_attr(g, "profile_fit_intercept", r.profile.fit_intercept);
  f.write_attr(g, "profile_fit_slope", r.profile.fit_slope);
  f.write_attr(g, "profile_bulk_margin", r.profile.bulk_margin);
  f.write(g + "/profile_count",
          std::vector<std::int64_t>(r.profile.count.begin(), r.profile.count.end()),
          {r.profile.count.size()});
  write_series(f, r.series, r.components.size());
  const auto& gs = r.gap_samples;
  f.write(g + "/gap_s", column(gs, [](const GapSample& x) { return x.s; }), {gs.size()});
  f.write(g + "/gap_v_n", column(gs, [](const GapSample& x) { return x.v_n; }), {gs.size()});
  f.write(g + "/gap_gdot_loc", column(gs, [](const GapSample& x) { return x.gdot_loc; }),
          {gs.size()});
}

void read_run_state(const h5::File& f, RunState& rs, bool& started, long& k) {
  const std::string g = "/run";
  auto a = [&](const char* name) { return f.read_attr_double(g, name); };
  // counters come back as doubles: a whole number in range before it becomes an integer
  auto count = [&](const char* name) {
    const double v = a(name);
    if (!(v >= 0.0 && v <= 1e15 && v == std::floor(v)))
      throw InputError(
          f.path(), g + "/" + name,
          fmt::format("{} is not a count (a whole number in [0, 1e15])", format_number(v)));
    return static_cast<long>(v);
  };
  started = a("started") != 0.0;
  k = count("k");
  rs.wall_impulse_abs = a("wall_impulse_abs");
  rs.sweeps_acc = a("sweeps_acc");
  rs.subs_acc = a("subs_acc");
  rs.acc_n = count("acc_n");
  rs.stress_n = count("stress_n");
  rs.gap_pairs_seen = static_cast<std::size_t>(count("gap_pairs_seen"));
  rs.fits = count("fits");
  rs.p0 = read_vector(f, g + "/p0");
  rs.wall_impulse = read_vector(f, g + "/wall_impulse");
  rs.sig_acc = f.read_double(g + "/sig_acc");
  rs.stress_acc = read_tensors(f, g + "/stress_acc");
  rs.vx_sum = f.read_double(g + "/vx_sum");
  RunResult& r = rs.res;
  r = RunResult();
  std::istringstream comps(f.read_string(g + "/components"));
  for (std::string line; std::getline(comps, line);)
    if (!line.empty()) r.components.push_back(line);
  r.min_gap = a("min_gap");
  r.max_sweeps_used = count("max_sweeps_used");
  r.max_substeps_used = count("max_substeps_used");
  r.warnings.unconverged_sweeps = count("warn_unconverged");
  r.warnings.substeps_capped = count("warn_capped");
  r.warnings.substeps_redone = count("warn_redone");
  r.warnings.gap_below_floor = count("warn_gap_floor");
  r.profile.fit_intercept = a("profile_fit_intercept");
  r.profile.fit_slope = a("profile_fit_slope");
  r.profile.bulk_margin = a("profile_bulk_margin");
  const auto cnt = f.read_int(g + "/profile_count");
  r.profile.count.assign(cnt.begin(), cnt.end());
  r.series = read_series(f, r.components.size());
  const auto s = f.read_double(g + "/gap_s"), vn = f.read_double(g + "/gap_v_n"),
             gl = f.read_double(g + "/gap_gdot_loc");
  if (vn.size() != s.size() || gl.size() != s.size())
    throw InputError(f.path(), "/run/gap_s", "the gap-sample arrays differ in length");
  if (rs.sig_acc.size() != r.components.size() || rs.stress_acc.size() != r.components.size())
    throw InputError(f.path(), "/run/sig_acc", "the stress sums do not match the run's components");
  if (r.profile.count.size() != rs.vx_sum.size())
    throw InputError(f.path(), "/run/profile_count", "the profile arrays differ in length");
  for (std::size_t q = 0; q < s.size(); ++q) r.gap_samples.push_back({s[q], vn[q], gl[q]});
}

}  // namespace

void write_checkpoint(const std::string& path, const Run& run) {
  const std::string tmp = path + ".tmp";
  {
    h5::File f(tmp, h5::File::Mode::kTruncate, kSealBytes);
    // fixed-length strings: the loader refuses variable-length ones unread (a corrupt heap
    // reference can crash libhdf5 itself)
    f.write_attr_fixed("/", "format", std::string(kFormat));
    f.write_attr_fixed("/", "sphlub_version", std::string(SPHLUB_VERSION));
    f.write_attr_fixed("/", "mode", std::string(run.mode()));
    f.write_string("/scene/text", run.scene().source_text);
    f.write_string("/scene/name", run.scene().name);
    f.write_string("/scene/directory", run.scene().directory);
    f.write_attr("/clock", "steps", static_cast<double>(run.step_count()));
    f.write_attr("/clock", "time", run.time());
    run.save(f);
    f.flush();
  }
  seal_file(tmp);  // the checksum the loader verifies before libhdf5 reads a byte
  move_into_place(tmp, path, false);
}

void Simulation::save(h5::File& f) const {
  f.write_attr("/clock", "sweep_count", static_cast<double>(integrator_.sweep_count()));
  write_spheres(f, spheres_);
  write_run_state(f, rs_, loop_started(), loop_steps());
}

long read_sweep_count(const h5::File& f, const std::string& path, const IntegratorParams& ip) {
  const double sweeps = f.read_attr_double("/clock", "sweep_count");
  if (!(sweeps >= 1.0 && sweeps <= static_cast<double>(ip.max_sweeps) &&
        sweeps == std::floor(sweeps)))
    throw InputError(path, "/clock/sweep_count",
                     fmt::format("{} is outside [1, integrator.max_sweeps = {}]",
                                 format_number(sweeps), ip.max_sweeps));
  return static_cast<long>(sweeps);
}

// A checkpoint is input like a scene: its spheres must be a state the scene can have, and its
// counters must agree with each other, before a run continues from it.
void check_spheres(const std::string& path, const Scene& sc, const Spheres& s, double rho) {
  const Geometry geo = sc.geometry();
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto where = [&] { return fmt::format("/spheres (sphere {})", i); };
    if (!s.x[i].allFinite() || !s.v[i].allFinite() || !s.omega[i].allFinite())
      throw InputError(path, where(), "a non-finite position or velocity");
    const double r = s.radius[i];
    if (!(r > 0.0) || !std::isfinite(r))
      throw InputError(path, where(), fmt::format("radius {} is not allowed (need > 0)", r));
    const double m = rho * 4.0 / 3.0 * kPi * r * r * r;
    if (!(std::abs(s.mass[i] - m) <= 1e-9 * m) ||
        !(std::abs(s.inertia[i] - 0.4 * m * r * r) <= 1e-9 * 0.4 * m * r * r))
      throw InputError(path, where(),
                       fmt::format("mass {:.6g} / moment of inertia {:.6g} differ from what the "
                                   "checkpoint's scene gives ({:.6g}, {:.6g}): the sphere data and "
                                   "the scene text do not belong together",
                                   s.mass[i], s.inertia[i], m, 0.4 * m * r * r));
    for (int k = 0; k < 3; ++k) {
      const double L = geo.box.length[k];
      if (geo.box.periodic[k] ? !(s.x[i][k] >= 0.0 && s.x[i][k] < L)
                              : (geo.wall_gap(s.x[i], r, 0) < -kOverlapStop * r ||
                                 geo.wall_gap(s.x[i], r, 1) < -kOverlapStop * r))
        throw InputError(path, where(),
                         fmt::format("position {:.6g} along {} lies outside the scene's box "
                                     "(length {:.6g})",
                                     s.x[i][k], "xyz"[k], L));
    }
  }
  if (sc.spheres.source == "packing") {
    const long want = packed_sphere_count(sc);
    if (static_cast<long>(s.size()) != want)
      throw InputError(path, "/spheres",
                       fmt::format("holds {} spheres; the checkpoint's scene packs {}: the sphere "
                                   "data and the scene text do not belong together",
                                   s.size(), want));
  }
  // the integrator stops a run at an overlap of kOverlapStop of the contact distance; a
  // checkpoint cannot hold a deeper one (e.g. two spheres at one position)
  const auto ov = find_overlaps(geo.box, s.x, s.radius, kOverlapStop * 2.0 * s.max_radius(), 1);
  if (!ov.empty())
    throw InputError(
        path, fmt::format("/spheres (spheres {} and {})", ov[0].first.i, ov[0].first.j),
        fmt::format("overlap (surface gap {:.4g} a): not a state a run can reach", ov[0].second));
}

// restart_run builds the Simulation from the checkpoint's spheres (checked), so its neighbour list
// and forces are already those of the checkpointed state; what is left is the integrator's sweep
// count and the run loop's state.
void Simulation::load(const h5::File& f) {
  const std::string& path = f.path();
  integrator_.set_sweep_count(read_sweep_count(f, path, scene_.integrator));
  bool started = false;
  long k = 0;
  read_run_state(f, rs_, started, k);
  if (k != step_count_)
    throw InputError(
        path, "/run",
        fmt::format("the run state is at step {} but the clock at step {}", k, step_count_));
  set_clock(step_count_, time_, started, k);
}

std::unique_ptr<Run> restart_run(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path, "--restart", "is a directory: give the checkpoint file (checkpoint.h5)");
  check_seal(path);
  const h5::File f(path, h5::File::Mode::kRead);
  if (!f.has_attr("/", "format"))
    throw InputError(path, "format", std::string("not a checkpoint (expected '") + kFormat + "')");
  if (f.attr_is_variable_string("/", "format"))
    throw InputError(path, "format",
                     "a variable-length string: not a checkpoint of this sphlub (format 1, "
                     "sphlub before 2026-12-24, stored such strings; restart it with the version "
                     "that wrote it, or rerun)");
  const std::string format = f.read_attr_string("/", "format", false);
  if (format != kFormat)
    throw InputError(path, "format", std::string("not a checkpoint (expected '") + kFormat + "')");
  Scene sc = parse_scene(f.read_string("/scene/text"), f.read_string("/scene/name"),
                         f.read_string("/scene/directory"));
  std::unique_ptr<Run> run;
  if (sc.fluid.enabled) {
    run = std::make_unique<FluidRun>(sc);
  } else {
    // the spheres of the checkpoint, so that a scene whose spheres come from a file that has
    // changed since still restarts (the scene's own spheres are not built)
    Spheres spheres = read_spheres(f);
    check_spheres(path, sc, spheres, sphere_density(sc));
    run = std::make_unique<Simulation>(sc, std::move(spheres));
  }
  if (f.has_attr("/", "mode") && f.read_attr_string("/", "mode", false) != run->mode())
    throw InputError(path, "mode",
                     fmt::format("the checkpoint says mode '{}', its scene gives '{}'",
                                 f.read_attr_string("/", "mode", false), run->mode()));
  const double steps = f.read_attr_double("/clock", "steps");
  const double time = f.read_attr_double("/clock", "time");
  const long planned = run->planned_steps();
  if (!(steps >= 0.0 && steps <= static_cast<double>(planned) && steps == std::floor(steps)))
    throw InputError(path, "/clock/steps",
                     fmt::format("{} is not a step of this run (a whole number in [0, {}])",
                                 format_number(steps), planned));
  const double dt = run->time_step();
  const double t_expect = steps * dt;
  if (!std::isfinite(time) || !(std::abs(time - t_expect) <= 1e-6 * std::max(1.0, t_expect)))
    throw InputError(path, "/clock/time",
                     fmt::format("{} does not match step {} x dt {:.6g} = {:.6g}",
                                 format_number(time), static_cast<long>(steps), dt, t_expect));
  run->set_clock(static_cast<long>(steps), time, false, 0);
  run->load(f);
  return run;
}

std::unique_ptr<Simulation> restart_from_checkpoint(const std::string& path) {
  std::unique_ptr<Run> run = restart_run(path);
  if (auto* sim = dynamic_cast<Simulation*>(run.get())) {
    run.release();
    return std::unique_ptr<Simulation>(sim);
  }
  throw InputError(
      path, "mode",
      fmt::format("a checkpoint of an {} run, not of lubrication dynamics", run->mode()));
}

}  // namespace sphlub
