// sphlub_ref_openmm: cross-check reference data for sphlub's Repulsion effect and its pair
// finding, computed by OpenMM (Reference platform, double precision).
//
// 1. A dense configuration (phi = 0.55, fully periodic cubic box, N equal spheres a = 1) is built
//    by Langevin compression with a soft overlap potential U = (k/2)(d - r)^2 for r < d on an
//    enlarged diameter d = 2a(1 + 1e-4), followed by an energy minimisation. The minimised
//    packing has (almost) no soft overlap, so the true surface gaps are >= ~2e-4 a, with a few
//    hundred pairs between 2e-4 and 1e-2 a: the range where the seed repulsion is steep.
// 2. On that configuration OpenMM evaluates, each in its own force group,
//    - the repulsion U(s) = -F0 ln(1 - e^(-tau s)), s = r - 2a (Sierou & Brady, J. Rheol. 46,
//      1031 (2002)), continued linearly below s_min (force held at F(s_min)), cut off at the
//      gap cutoff_tau/tau, for tau^-1 = 1e-2 a and 1e-3 a: total energy and forces;
//    - pair counts: a force with energy step(rc - r) and cut-off rc has energy = the number of
//      pairs with centre distance r < rc.
// 3. One HDF5 file in the layout of reference/ref_data.hpp.
// 4. SPH pressure forces (physics.md 2.1-2.3), a second file: fluid particles on a simple cubic
//    lattice (n_side^3 sites at (i + 1/2) dx, spacing dx = 0.25, fully periodic cube of side
//    n_side dx), every coordinate jittered uniformly by +-0.1 dx. For each kernel (quintic
//    spline, h = r_c/3; Wendland C2, h = r_c/2; r_c = 4 dx) OpenMM's CustomGBForce evaluates
//      rho_i = sum_{j != i} m W(r_ij) + m W(0)   (ParticlePair computed value + self term),
//      E = sum_i m u(rho_i),  u(rho) = c^2 (ln rho + rho_ref/rho) - p_b/rho,
//    so that u'(rho) = p(rho)/rho^2 with the linear EOS p = c^2 (rho - rho_ref) + p_b, and
//    OpenMM's force -dE/dx_i = -sum_j m^2 (p_i/rho_i^2 + p_j/rho_j^2) grad_i W_ij is the
//    symmetric SPH pressure force (Espanol & Revenga, Phys. Rev. E 67, 026705 (2003)). The
//    kernels are OpenMM expressions in r with step() pieces, cut off (CutoffPeriodic) exactly at
//    their support r_c <= L/2. The per-particle densities are read from OpenMM too: a probe force
//    (same computed values, energy sel_i rho_i with a one-hot per-particle sel) is evaluated once
//    per particle. The driver checks them, and OpenMM's energy, against its own O(N^2) sums over
//    minimum images (its own kernel formulas, not sphlub's), and stops if they differ > 1e-13.
//    m = rho_ref dx^3, rho_ref = 1, c = 2, p_b = 0.1 c^2. Stored: openmm_sph_pressure.h5
//    (n_side 12, N = 1728, L = 3 = 3 r_c); live: openmm_live_sph.h5 (n_side 8, N = 512,
//    L = 2 = 2 r_c). Layout (besides /provenance and /config, radius dx/2, v = omega = 0):
//      /sph               attributes n_side, dx, jitter (in dx), m, rho_ref, c, p_b, eos
//      /sph/KERNEL        (quintic, wendland_c2) attributes kernel, h, r_c, w0 (= W(0)),
//                         density_source; force [n x 3] (OpenMM), density [n] (rho_i, OpenMM),
//                         density_direct [n] (the driver's O(N^2) sum), energy [1] (OpenMM)
//
// OpenMM's units are read as sphlub's: nm = a, kJ/mol = F0 a (the custom forces have no
// unit conversion inside). The thermostat temperature is set so that kT = 1 in those units.
//
// Usage: sphlub_ref_openmm [--live] [--seed N|random] [--n N] [--only dense|sph] --out-dir DIR
#include <OpenMM.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/box.hpp"
#include "core/spheres.hpp"
#include "core/types.hpp"
#include "io/hdf5_file.hpp"
#include "reference/brute_force_pairs.hpp"
#include "reference/ref_data.hpp"

namespace sphlub {
namespace {

constexpr double kPi = 3.14159265358979323846;
// OpenMM's Boltzmann constant in kJ/(mol K) (openmm/Units.h: BOLTZ = R/1000).
constexpr double kBoltz = 0.00831446261815324;
constexpr std::int64_t kMaxSeed = std::int64_t{1} << 53;  // stored exactly as a double attribute

// ---------------------------------------------------------------------------------------------
// Command line

struct Options {
  bool live = false;
  std::int64_t seed = 20261216;
  int n = 0;  // 0: the default of the mode (500 stored, 200 live)
  bool dense = true;  // write the dense-packing file (repulsion, pair counts)
  bool sph = true;    // write the SPH pressure file
  std::string out_dir;
  std::string command;
};

const char* const kUsage =
    "usage: sphlub_ref_openmm [--live] [--seed N|random] [--n N] [--only dense|sph] --out-dir "
    "DIR\n"
    "  --live          small quick set (N = 200 spheres, 8^3 SPH particles), files\n"
    "                  openmm_live.h5 and openmm_live_sph.h5\n"
    "  --seed N        non-negative integer below 2^53, or 'random' (default 20261216)\n"
    "  --n N           number of spheres (50 .. 5000; default 500, live 200)\n"
    "  --only WHAT     write only the dense packing file (dense) or only the SPH pressure file\n"
    "                  (sph); default both\n"
    "  --out-dir DIR   directory for the HDF5 files (created if missing)\n";

[[noreturn]] void bad_args(const std::string& msg) {
  std::cerr << "sphlub_ref_openmm: " << msg << "\n" << kUsage;
  std::exit(2);
}

std::int64_t parse_int(const std::string& flag, const std::string& text, std::int64_t lo,
                       std::int64_t hi) {
  std::size_t used = 0;
  long long v = 0;
  try {
    v = std::stoll(text, &used);
  } catch (const std::exception&) {
    bad_args(flag + " expects an integer, got '" + text + "'");
  }
  if (used != text.size()) bad_args(flag + " expects an integer, got '" + text + "'");
  if (v < lo || v >= hi) {
    bad_args(flag + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "), got " +
             text);
  }
  return v;
}

// 31 random bits: plenty for a seed and exact in the stored double.
std::int64_t random_seed() {
  std::random_device rd;
  return static_cast<std::int64_t>(rd() & 0x7fffffffu);
}

Options parse_args(int argc, char** argv) {
  Options o;
  for (int i = 0; i < argc; ++i) {
    if (i > 0) o.command += ' ';
    o.command += argv[i];
  }
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) bad_args(a + " needs a value");
      return argv[++i];
    };
    if (a == "--live") {
      o.live = true;
    } else if (a == "--seed") {
      const std::string v = value();
      o.seed = v == "random" ? random_seed() : parse_int(a, v, 0, kMaxSeed);
    } else if (a == "--n") {
      o.n = static_cast<int>(parse_int(a, value(), 50, 5001));
    } else if (a == "--only") {
      const std::string v = value();
      if (v != "dense" && v != "sph") bad_args("--only expects 'dense' or 'sph', got '" + v + "'");
      o.dense = v == "dense";
      o.sph = v == "sph";
    } else if (a == "--out-dir") {
      o.out_dir = value();
    } else if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      std::exit(0);
    } else {
      bad_args("unknown argument '" + a + "'");
    }
  }
  if (o.out_dir.empty()) bad_args("--out-dir is required");
  if (o.n == 0) o.n = o.live ? 200 : 500;
  return o;
}

// ---------------------------------------------------------------------------------------------
// Compression

struct Protocol {
  int n = 500;
  double phi_start = 0.05;
  double phi_end = 0.55;
  double stage_ratio = 1.03;  // phi grows by this factor per stage
  int steps_per_stage = 200;
  int final_steps = 2000;              // Langevin steps at phi_end before the minimisation
  double d_soft = 2.0 * (1.0 + 1e-4);  // enlarged diameter of the soft overlap potential
  // Stiffness k (kT/a^2): thermal overlaps ~ sqrt(kT/k) = 0.01 a, so the soft spheres behave
  // nearly as hard ones of diameter d during the compression.
  double k_soft = 1e4;
  double kT = 1.0;
  double gamma = 10.0;          // friction (1/time): damps the overlaps a rescaling creates
  double dt = 2e-3;             // omega dt = sqrt(2 k/m) dt = 0.28 for m = 1: well inside stability
  double min_tolerance = 1e-6;  // RMS force (F0) at which the minimiser stops
};

Protocol protocol_for(const Options& o) {
  Protocol p;
  p.n = o.n;
  if (o.live) {
    p.stage_ratio = 1.05;
    p.steps_per_stage = 150;
    p.final_steps = 1000;
  }
  return p;
}

std::string describe(const Protocol& p) {
  std::ostringstream os;
  os << "Dense packing by Langevin compression (OpenMM LangevinMiddleIntegrator, Reference "
        "platform): N = "
     << p.n << " spheres a = 1, random sequential placement at phi = " << p.phi_start
     << " in a periodic cube; soft overlap potential U = (k/2)(d - r)^2 for r < d, d = " << p.d_soft
     << ", k = " << p.k_soft << " kT/a^2, kT = " << p.kT << ", friction " << p.gamma
     << ", dt = " << p.dt << "; phi raised by a factor " << p.stage_ratio << " per stage to "
     << p.phi_end << " (positions rescaled), " << p.steps_per_stage << " steps per stage, "
     << p.final_steps
     << " steps at the end; then L-BFGS minimisation (LocalEnergyMinimizer, tolerance "
     << p.min_tolerance << "). Velocities and omega stored as zero (only positions matter).";
  return os.str();
}

double box_length(int n, double phi) {
  return std::cbrt(n * (4.0 / 3.0) * kPi / phi);
}

OpenMM::Platform& reference_platform() {
  OpenMM::Platform::loadPluginsFromDirectory(OpenMM::Platform::getDefaultPluginsDirectory());
  return OpenMM::Platform::getPlatformByName("Reference");
}

void set_cubic_box(OpenMM::Context& ctx, double L) {
  ctx.setPeriodicBoxVectors(OpenMM::Vec3(L, 0, 0), OpenMM::Vec3(0, L, 0), OpenMM::Vec3(0, 0, L));
}

// Random sequential addition without soft overlaps (trivial at phi = 0.05).
std::vector<OpenMM::Vec3> random_placement(const Protocol& p, double L, std::mt19937_64& rng) {
  Box box;
  box.length = Vec3(L, L, L);
  std::uniform_real_distribution<double> u(0.0, L);
  std::vector<Vec3> x;
  while (static_cast<int>(x.size()) < p.n) {
    const Vec3 c(u(rng), u(rng), u(rng));
    const bool free = std::none_of(
        x.begin(), x.end(), [&](const Vec3& y) { return box.min_image(c - y).norm() < p.d_soft; });
    if (free) x.push_back(c);
  }
  std::vector<OpenMM::Vec3> out;
  for (const Vec3& c : x) out.emplace_back(c.x(), c.y(), c.z());
  return out;
}

void build_soft_system(OpenMM::System& sys, const Protocol& p, double L) {
  for (int i = 0; i < p.n; ++i) sys.addParticle(1.0);
  sys.setDefaultPeriodicBoxVectors(OpenMM::Vec3(L, 0, 0), OpenMM::Vec3(0, L, 0),
                                   OpenMM::Vec3(0, 0, L));
  auto* f = new OpenMM::CustomNonbondedForce("0.5*k_soft*(d_soft - r)^2");
  f->addGlobalParameter("k_soft", p.k_soft);
  f->addGlobalParameter("d_soft", p.d_soft);
  f->setNonbondedMethod(OpenMM::CustomNonbondedForce::CutoffPeriodic);
  f->setCutoffDistance(p.d_soft);
  f->setUseSwitchingFunction(false);
  f->setUseLongRangeCorrection(false);
  for (int i = 0; i < p.n; ++i) f->addParticle({});
  sys.addForce(f);  // the System owns it
}

// Shrinks the box to L_new, rescaling the (wrapped) positions affinely.
void rescale(OpenMM::Context& ctx, double L_old, double L_new) {
  std::vector<OpenMM::Vec3> x = ctx.getState(OpenMM::State::Positions, true).getPositions();
  for (auto& r : x) r *= L_new / L_old;
  set_cubic_box(ctx, L_new);
  ctx.setPositions(x);
}

double energy_per_sphere(const OpenMM::Context& ctx, int n) {
  return ctx.getState(OpenMM::State::Energy).getPotentialEnergy() / n;
}

void minimise(OpenMM::Context& ctx, const Protocol& p) {
  OpenMM::LocalEnergyMinimizer::minimize(ctx, p.min_tolerance, 0);
  std::printf("  minimised: U/N = %.3e kT\n", energy_per_sphere(ctx, p.n));
}

// Runs the protocol; returns the wrapped final positions and the box.
std::vector<Vec3> compress(const Protocol& p, std::int64_t seed, Box& box) {
  std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
  double L = box_length(p.n, p.phi_start);
  OpenMM::System sys;
  build_soft_system(sys, p, L);
  OpenMM::LangevinMiddleIntegrator integ(p.kT / kBoltz, p.gamma, p.dt);
  // OpenMM draws a fresh seed for 0; keep the run reproducible with a positive one.
  integ.setRandomNumberSeed(static_cast<int>(seed % 2147483646) + 1);
  OpenMM::Context ctx(sys, integ, reference_platform());
  ctx.setPositions(random_placement(p, L, rng));
  double phi = p.phi_start;
  for (int stage = 1; phi < p.phi_end; ++stage) {
    phi = std::min(phi * p.stage_ratio, p.phi_end);
    const double L_new = box_length(p.n, phi);
    rescale(ctx, L, L_new);
    L = L_new;
    integ.step(phi < p.phi_end ? p.steps_per_stage : p.final_steps);
    if (stage % 10 == 0 || phi >= p.phi_end) {
      std::printf("  stage %3d  phi = %.4f  L = %.4f  U/N = %.3e kT\n", stage, phi, L,
                  energy_per_sphere(ctx, p.n));
      std::fflush(stdout);
    }
  }
  minimise(ctx, p);
  box.length = Vec3(L, L, L);
  box.periodic = {true, true, true};
  // Named: getPositions() returns a reference into the State.
  const OpenMM::State st = ctx.getState(OpenMM::State::Positions, true);
  std::vector<Vec3> x;
  for (const OpenMM::Vec3& r : st.getPositions()) x.push_back(box.wrap(Vec3(r[0], r[1], r[2])));
  return x;
}

// ---------------------------------------------------------------------------------------------
// Reference values

struct RepulsionCase {
  std::string name;  // group under /repulsion
  double tau_inv = 0.0;
  double s_min = 1e-7;       // sphlub's RepulsionParams default
  double cutoff_tau = 20.0;  // ditto: cut-off gap = cutoff_tau / tau
  double energy = 0.0;
  std::vector<Vec3> force;
  double cutoff_gap() const { return cutoff_tau * tau_inv; }
};

struct Results {
  std::vector<RepulsionCase> repulsion;
  std::vector<double> count_cutoff{2.0001, 2.001, 2.01, 2.1, 2.5, 3.0};
  std::vector<std::int64_t> count;
};

// The seed's repulsion, exactly as sphlub's Repulsion::energy defines it: U(s) for s >= s_min,
// U(s_min) + F(s_min)(s_min - s) below (F = -dU/ds, so the force is F(s_min) there). TAU and
// SMIN stand for the force's global parameters.
const char* const kRepulsionExpr =
    "select(step(s - SMIN), -log(1 - exp(-TAU*s)), umin + fmin*(SMIN - s));"
    "umin = -log(1 - exp(-TAU*SMIN));"
    "fmin = TAU*exp(-TAU*SMIN)/(1 - exp(-TAU*SMIN));"
    "s = r - 2";

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t k = s.find(from); k != std::string::npos; k = s.find(from, k + to.size()))
    s.replace(k, from.size(), to);
  return s;
}

// `tag` keeps the global parameter names unique per force: OpenMM shares equal names across
// the forces of a Context.
OpenMM::CustomNonbondedForce* repulsion_force(const RepulsionCase& c, const std::string& tag) {
  const std::string tau = "tau_" + tag, smin = "smin_" + tag;
  const std::string expr = replace_all(replace_all(kRepulsionExpr, "TAU", tau), "SMIN", smin);
  auto* f = new OpenMM::CustomNonbondedForce(expr);
  f->addGlobalParameter(tau, 1.0 / c.tau_inv);
  f->addGlobalParameter(smin, c.s_min);
  f->setCutoffDistance(2.0 + c.cutoff_gap());
  return f;
}

OpenMM::CustomNonbondedForce* count_force(double rc, const std::string& tag) {
  const std::string name = "rc_" + tag;
  auto* f = new OpenMM::CustomNonbondedForce("step(" + name + " - r)");
  f->addGlobalParameter(name, rc);
  f->setCutoffDistance(rc);
  return f;
}

// Suffix for the global parameters of the force in group g ("g0", "g1", ...).
std::string group_tag(int g) {
  std::string t = "g";
  t += std::to_string(g);
  return t;
}

void add_to(OpenMM::System& sys, OpenMM::CustomNonbondedForce* f, int group) {
  f->setNonbondedMethod(OpenMM::CustomNonbondedForce::CutoffPeriodic);
  f->setUseSwitchingFunction(false);
  f->setUseLongRangeCorrection(false);
  for (int i = 0; i < sys.getNumParticles(); ++i) f->addParticle({});
  f->setForceGroup(group);
  sys.addForce(f);
}

Results evaluate(const Box& box, const std::vector<Vec3>& x) {
  Results res;
  res.repulsion.resize(2);
  res.repulsion[0].name = "tau_inv_1e-2";
  res.repulsion[0].tau_inv = 1e-2;
  res.repulsion[1].name = "tau_inv_1e-3";
  res.repulsion[1].tau_inv = 1e-3;
  OpenMM::System sys;
  for (std::size_t i = 0; i < x.size(); ++i) sys.addParticle(1.0);
  const double L = box.length.x();
  sys.setDefaultPeriodicBoxVectors(OpenMM::Vec3(L, 0, 0), OpenMM::Vec3(0, L, 0),
                                   OpenMM::Vec3(0, 0, L));
  int group = 0;  // one force group per quantity, read back one at a time
  for (const RepulsionCase& c : res.repulsion) {
    add_to(sys, repulsion_force(c, group_tag(group)), group);
    ++group;
  }
  for (double rc : res.count_cutoff) {
    add_to(sys, count_force(rc, group_tag(group)), group);
    ++group;
  }
  OpenMM::VerletIntegrator integ(1e-3);  // never stepped
  OpenMM::Context ctx(sys, integ, reference_platform());
  std::vector<OpenMM::Vec3> pos;
  for (const Vec3& r : x) pos.emplace_back(r.x(), r.y(), r.z());
  ctx.setPositions(pos);
  group = 0;
  for (RepulsionCase& c : res.repulsion) {
    const OpenMM::State st =
        ctx.getState(OpenMM::State::Energy | OpenMM::State::Forces, false, 1 << group++);
    c.energy = st.getPotentialEnergy();
    for (const auto& f : st.getForces()) c.force.emplace_back(f[0], f[1], f[2]);
  }
  for (std::size_t k = 0; k < res.count_cutoff.size(); ++k) {
    const double e = ctx.getState(OpenMM::State::Energy, false, 1 << group++).getPotentialEnergy();
    // A sum of ones is exact in double; anything else means the force is not what we think.
    if (e != std::nearbyint(e)) throw std::runtime_error("pair count not integral");
    res.count.push_back(std::llround(e));
  }
  return res;
}

// ---------------------------------------------------------------------------------------------
// Summary and output

struct GapStats {
  double min_gap = 0.0;
  std::size_t below_1e4 = 0, in_1e4_1e2 = 0;
};

GapStats gap_stats(const Box& box, const std::vector<Vec3>& x) {
  GapStats g;
  g.min_gap = 1e300;
  for (const IndexPair& p : brute_force_pairs(box, x, 2.01)) {
    const double s = box.min_image(x[p.i] - x[p.j]).norm() - 2.0;
    g.min_gap = std::min(g.min_gap, s);
    if (s < 1e-4) ++g.below_1e4;
    if (s >= 1e-4 && s < 1e-2) ++g.in_1e4_1e2;
  }
  return g;
}

// Smallest |r - rc| over all pairs and stored cut-offs: a count is only robust to round-off in
// the distance if no pair sits within ~1e-12 a of its cut-off.
double count_margin(const Box& box, const std::vector<Vec3>& x, const Results& res) {
  double m = 1e300;
  for (const IndexPair& p : brute_force_pairs(box, x, res.count_cutoff.back() + 0.01)) {
    const double r = box.min_image(x[p.i] - x[p.j]).norm();
    for (double rc : res.count_cutoff) m = std::min(m, std::abs(r - rc));
  }
  return m;
}

void write_results(h5::File& f, const Results& res) {
  for (const RepulsionCase& c : res.repulsion) {
    const std::string g = "/repulsion/" + c.name;
    f.write(g + "/force", c.force);
    f.write(g + "/energy", std::vector<double>{c.energy}, {1});
    f.write_attr(g, "tau_inv", c.tau_inv);
    f.write_attr(g, "s_min", c.s_min);
    f.write_attr(g, "cutoff_gap", c.cutoff_gap());
    f.write_attr(g, "f0", 1.0);
  }
  const std::size_t k = res.count_cutoff.size();
  f.write("/pair_counts/cutoff", res.count_cutoff, {k});
  f.write("/pair_counts/count", res.count, {k});
}

std::string notes(const Protocol& p, const Box& box, const GapStats& g) {
  std::ostringstream os;
  os << describe(p) << " Result: phi = " << p.n * (4.0 / 3.0) * kPi / box.volume()
     << ", L = " << box.length.x() << ", min surface gap = " << g.min_gap << " a, " << g.below_1e4
     << " pairs with gap < 1e-4 a, " << g.in_1e4_1e2 << " pairs with 1e-4 <= gap < 1e-2 a.";
  return os.str();
}

void print_summary(const Box& box, const std::vector<Vec3>& x, const GapStats& g,
                   const Results& res) {
  std::printf("  phi = %.6f, min gap = %.3e a, %zu pairs gap < 1e-4, %zu pairs 1e-4..1e-2\n",
              x.size() * (4.0 / 3.0) * kPi / box.volume(), g.min_gap, g.below_1e4, g.in_1e4_1e2);
  for (const RepulsionCase& c : res.repulsion)
    std::printf("  repulsion %s: energy = %.17g\n", c.name.c_str(), c.energy);
  for (std::size_t k = 0; k < res.count.size(); ++k)
    std::printf("  pairs r < %g: %lld\n", res.count_cutoff[k],
                static_cast<long long>(res.count[k]));
  std::printf("  smallest |r - rc| over the count cut-offs: %.3e a\n", count_margin(box, x, res));
}

int run(const Options& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const Protocol p = protocol_for(o);
  std::printf("sphlub_ref_openmm: OpenMM %s, seed %lld, N = %d\n",
              OpenMM::Platform::getOpenMMVersion().c_str(), static_cast<long long>(o.seed), p.n);
  Box box;
  Spheres s;
  s.resize(p.n);  // radius 1, v = omega = 0
  s.x = compress(p, o.seed, box);
  const GapStats g = gap_stats(box, s.x);
  const Results res = evaluate(box, s.x);
  refdata::Provenance prov;
  prov.code = "OpenMM";
  prov.code_version = OpenMM::Platform::getOpenMMVersion();
  prov.command = o.command;
  prov.seed = o.seed;
  prov.date = refdata::utc_now();
  prov.notes = notes(p, box, g);
  std::filesystem::create_directories(o.out_dir);
  const std::string path = o.out_dir + (o.live ? "/openmm_live.h5" : "/openmm_dense_phi055.h5");
  {
    h5::File f(path, h5::File::Mode::kTruncate);
    refdata::write_provenance(f, prov);
    refdata::write_config(f, box, s);
    write_results(f, res);
  }
  print_summary(box, s.x, g, res);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("wrote %s (%.1f s)\n", path.c_str(), secs);
  return 0;
}

}  // namespace
}  // namespace sphlub

int main(int argc, char** argv) {
  const sphlub::Options o = sphlub::parse_args(argc, argv);
  try {
    return sphlub::run(o);
  } catch (const std::exception& e) {
    std::cerr << "sphlub_ref_openmm: " << e.what() << "\n";
    return 1;
  }
}
