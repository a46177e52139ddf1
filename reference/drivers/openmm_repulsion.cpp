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
//    their support r_c <= L/2. The per-particle densities are read from OpenMM too: a probe
//    force with the same computed values and energy sum_i rho_i sum_k delta(slot_i - k) s_k
//    gives rho_i as the energy parameter derivative dE/ds_k for the particle in slot k (64
//    particles per evaluation). The driver checks them, and OpenMM's energy, against its own
//    O(N^2) sums over minimum images (its own kernel formulas, not sphlub's), and stops if they
//    differ by more than 1e-13 relative.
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
#include <map>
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
  int n = 0;          // 0: the default of the mode (500 stored, 200 live)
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

// ---------------------------------------------------------------------------------------------
// SPH pressure forces

struct SphSetup {
  int n_side = 12;        // lattice sites per direction
  double dx = 0.25;       // lattice spacing
  double jitter = 0.1;    // half-width of the uniform jitter of each coordinate, in dx
  double rc_in_dx = 4.0;  // kernel support r_c / dx (sphlub's default resolution)
  double rho_ref = 1.0;
  double c = 2.0;
  double pb_in_c2 = 0.1;  // background pressure p_b / c^2

  int n() const { return n_side * n_side * n_side; }
  double box_length() const { return n_side * dx; }
  double rc() const { return rc_in_dx * dx; }
  double mass() const { return rho_ref * dx * dx * dx; }
  double p_b() const { return pb_in_c2 * c * c; }
  double pressure(double rho) const { return c * c * (rho - rho_ref) + p_b(); }
  // Specific energy with u'(rho) = p(rho)/rho^2.
  double u(double rho) const { return c * c * (std::log(rho) + rho_ref / rho) - p_b() / rho; }
};

SphSetup sph_setup_for(const Options& o) {
  SphSetup s;
  if (o.live) s.n_side = 8;  // L = 2 = 2 r_c: the smallest box the minimum image allows
  return s;
}

// A kernel as this driver writes it, from the papers (physics.md 2.1), independent of sphlub's
// src/kernels: a closed form for the driver's direct sums and the same as an OpenMM expression
// in q = r/h with the normalisation KC (a global parameter).
struct SphKernel {
  enum class Kind { kQuintic, kWendlandC2 };
  Kind kind = Kind::kQuintic;
  std::string name;
  double h = 0.0;
  double support = 0.0;
  double norm = 0.0;  // C: W = C w(q)
  std::string expr;   // OpenMM expression for W, in q and KC

  double w(double r) const {
    const double q = r / h;
    if (!(q < support / h)) return 0.0;
    if (kind == Kind::kQuintic) {
      const auto p5 = [](double t) { return t > 0.0 ? t * t * t * t * t : 0.0; };
      return norm * (p5(3.0 - q) - 6.0 * p5(2.0 - q) + 15.0 * p5(1.0 - q));
    }
    const double t = 1.0 - 0.5 * q;
    return norm * t * t * t * t * (1.0 + 2.0 * q);
  }
};

SphKernel make_kernel(SphKernel::Kind kind, double rc) {
  SphKernel k;
  k.kind = kind;
  k.support = rc;
  if (kind == SphKernel::Kind::kQuintic) {
    // Morris, Fox & Zhu, J. Comput. Phys. 136, 214 (1997); exact 3D normalisation 1/(120 pi h^3).
    k.name = "quintic";
    k.h = rc / 3.0;
    k.norm = 1.0 / (120.0 * kPi * k.h * k.h * k.h);
    k.expr = "KC*(step(3-q)*(3-q)^5 - 6*step(2-q)*(2-q)^5 + 15*step(1-q)*(1-q)^5)";
  } else {
    // Wendland, Adv. Comput. Math. 4, 389 (1995): 21/(16 pi h^3) (1 - q/2)^4 (1 + 2q), q < 2.
    k.name = "wendland_c2";
    k.h = rc / 2.0;
    k.norm = 21.0 / (16.0 * kPi * k.h * k.h * k.h);
    k.expr = "KC*step(2-q)*(1-q/2)^4*(1+2*q)";
  }
  return k;
}

// Simple cubic lattice, sites (i + 1/2) dx, each coordinate jittered by U(-jitter dx, jitter dx).
std::vector<Vec3> jittered_lattice(const SphSetup& s, std::int64_t seed, Box& box) {
  const double L = s.box_length();
  box.length = Vec3(L, L, L);
  box.periodic = {true, true, true};
  std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
  std::uniform_real_distribution<double> u(-s.jitter * s.dx, s.jitter * s.dx);
  std::vector<Vec3> x;
  x.reserve(static_cast<std::size_t>(s.n()));
  for (int ix = 0; ix < s.n_side; ++ix) {
    for (int iy = 0; iy < s.n_side; ++iy) {
      for (int iz = 0; iz < s.n_side; ++iz) {
        const int idx[3] = {ix, iy, iz};
        Vec3 p;
        for (int k = 0; k < 3; ++k)
          p[k] = (idx[k] + 0.5) * s.dx + u(rng);  // draws in x, y, z order
        x.push_back(box.wrap(p));
      }
    }
  }
  return x;
}

// Densities per probe evaluation (see sph_force).
constexpr int kProbeSlots = 64;

std::string probe_param(const std::string& tag, int slot) {
  std::string name = "sel";
  name += std::to_string(slot);
  return name + "_" + tag;
}

// The SPH CustomGBForce: computed values rhop (pairs, r < r_c) and rho = rhop + m W(0); energy
// sum_i m u(rho_i). With `probe` the energy is instead sum_i rho_i sum_k delta(slot_i - k) s_k
// over kProbeSlots global parameters s_k, with a per-particle parameter slot: its derivative
// dE/ds_k is rho_i of the one particle in slot k (a batch of particles per evaluation, read as
// energy parameter derivatives; particles not in the batch get slot = -1). `tag` keeps the
// global parameter names unique per force.
OpenMM::CustomGBForce* sph_force(const SphSetup& s, const SphKernel& k, const std::string& tag,
                                 bool probe, int n) {
  const std::string kc = "kc_" + tag, h = "h_" + tag, m = "m_" + tag, c2 = "c2_" + tag,
                    rr = "rhoref_" + tag, pb = "pb_" + tag;
  auto* f = new OpenMM::CustomGBForce();
  f->addGlobalParameter(kc, k.norm);
  f->addGlobalParameter(h, k.h);
  f->addGlobalParameter(m, s.mass());
  const std::string w = replace_all(k.expr, "KC", kc);
  f->addComputedValue("rhop", m + "*" + w + "; q = r/" + h, OpenMM::CustomGBForce::ParticlePair);
  // The self term through the same expression at r = 0.
  f->addComputedValue("rho", "rhop + " + m + "*" + w + "; q = 0",
                      OpenMM::CustomGBForce::SingleParticle);
  if (probe) {
    f->addPerParticleParameter("slot");
    std::string sum;
    for (int q = 0; q < kProbeSlots; ++q) {
      const std::string name = probe_param(tag, q);
      f->addGlobalParameter(name, 1.0);
      f->addEnergyParameterDerivative(name);
      if (q > 0) sum += " + ";
      sum += "delta(slot - " + std::to_string(q) + ")*" + name;
    }
    f->addEnergyTerm("rho*(" + sum + ")", OpenMM::CustomGBForce::SingleParticle);
  } else {
    f->addGlobalParameter(c2, s.c * s.c);
    f->addGlobalParameter(rr, s.rho_ref);
    f->addGlobalParameter(pb, s.p_b());
    f->addEnergyTerm(m + "*(" + c2 + "*(log(rho) + " + rr + "/rho) - " + pb + "/rho)",
                     OpenMM::CustomGBForce::SingleParticle);
  }
  f->setNonbondedMethod(OpenMM::CustomGBForce::CutoffPeriodic);
  f->setCutoffDistance(k.support);  // = the kernel support: no pair beyond it, none inside lost
  for (int i = 0; i < n; ++i)
    f->addParticle(probe ? std::vector<double>{-1.0} : std::vector<double>{});
  return f;
}

struct SphCase {
  SphKernel kernel;
  double energy = 0.0;                 // OpenMM
  std::vector<Vec3> force;             // OpenMM
  std::vector<double> density;         // rho_i, OpenMM (probe force)
  std::vector<double> density_direct;  // rho_i, the driver's O(N^2) sum
  double energy_direct = 0.0;          // sum_i m u(rho_i) from density_direct
  double density_dev = 0.0;            // max_i |rho_i - rho_direct_i| / rho_direct_i
  double energy_dev = 0.0;             // |E - E_direct| / |E_direct|
  double seconds = 0.0;
};

// Plain O(N^2) sums over minimum images with the driver's kernel.
void direct_density(const SphSetup& s, const Box& box, const std::vector<Vec3>& x, SphCase& c) {
  const double m = s.mass();
  c.density_direct.assign(x.size(), m * c.kernel.w(0.0));
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (std::size_t j = i + 1; j < x.size(); ++j) {
      const double r = box.min_image(x[i] - x[j]).norm();
      if (r >= c.kernel.support) continue;
      const double w = m * c.kernel.w(r);
      c.density_direct[i] += w;
      c.density_direct[j] += w;
    }
  }
  c.energy_direct = 0.0;
  for (double rho : c.density_direct) c.energy_direct += m * s.u(rho);
}

SphCase evaluate_sph(const SphSetup& s, const SphKernel& k, const Box& box,
                     const std::vector<Vec3>& x) {
  const auto t0 = std::chrono::steady_clock::now();
  const double L = box.length.x();
  // OpenMM's CutoffPeriodic needs r_c <= L/2 (one image per pair inside the support).
  if (!(2.0 * k.support <= L)) throw std::runtime_error("SPH: box smaller than 2 r_c");
  SphCase c;
  c.kernel = k;
  const int n = static_cast<int>(x.size());
  OpenMM::System sys;
  for (int i = 0; i < n; ++i) sys.addParticle(1.0);
  sys.setDefaultPeriodicBoxVectors(OpenMM::Vec3(L, 0, 0), OpenMM::Vec3(0, L, 0),
                                   OpenMM::Vec3(0, 0, L));
  OpenMM::CustomGBForce* main = sph_force(s, k, group_tag(0), false, n);
  main->setForceGroup(0);
  sys.addForce(main);  // the System owns both; the pointers stay valid while sys lives
  OpenMM::CustomGBForce* probe = sph_force(s, k, group_tag(1), true, n);
  probe->setForceGroup(1);
  sys.addForce(probe);
  OpenMM::VerletIntegrator integ(1e-3);  // never stepped
  OpenMM::Context ctx(sys, integ, reference_platform());
  std::vector<OpenMM::Vec3> pos;
  for (const Vec3& r : x) pos.emplace_back(r.x(), r.y(), r.z());
  ctx.setPositions(pos);
  {
    const OpenMM::State st = ctx.getState(OpenMM::State::Energy | OpenMM::State::Forces, false, 1);
    c.energy = st.getPotentialEnergy();
    for (const auto& f : st.getForces()) c.force.emplace_back(f[0], f[1], f[2]);
  }
  // rho_i from the probe, kProbeSlots particles per evaluation.
  c.density.resize(x.size());
  const std::string tag = group_tag(1);
  for (int first = 0; first < n; first += kProbeSlots) {
    const int last = std::min(n, first + kProbeSlots);
    for (int i = std::max(0, first - kProbeSlots); i < last; ++i)
      probe->setParticleParameters(i, {i < first ? -1.0 : static_cast<double>(i - first)});
    probe->updateParametersInContext(ctx);
    const OpenMM::State st = ctx.getState(OpenMM::State::ParameterDerivatives, false, 2);
    const std::map<std::string, double>& d = st.getEnergyParameterDerivatives();
    for (int i = first; i < last; ++i) c.density[i] = d.at(probe_param(tag, i - first));
  }
  direct_density(s, box, x, c);
  for (std::size_t i = 0; i < x.size(); ++i) {
    c.density_dev =
        std::max(c.density_dev, std::abs(c.density[i] - c.density_direct[i]) / c.density_direct[i]);
  }
  c.energy_dev = std::abs(c.energy - c.energy_direct) / std::abs(c.energy_direct);
  // Both are double-precision sums of the same closed forms: anything beyond round-off means
  // OpenMM does not evaluate what this driver thinks it does.
  if (!(c.density_dev <= 1e-13) || !(c.energy_dev <= 1e-13)) {
    std::ostringstream os;
    os << "SPH " << k.name << ": OpenMM and the direct sums disagree (density " << c.density_dev
       << ", energy " << c.energy_dev << ")";
    throw std::runtime_error(os.str());
  }
  c.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return c;
}

void write_sph(h5::File& f, const SphSetup& s, const std::vector<SphCase>& cases) {
  f.make_group("/sph");
  f.write_attr_int("/sph", "n_side", s.n_side);
  f.write_attr("/sph", "dx", s.dx);
  f.write_attr("/sph", "jitter", s.jitter);
  f.write_attr("/sph", "m", s.mass());
  f.write_attr("/sph", "rho_ref", s.rho_ref);
  f.write_attr("/sph", "c", s.c);
  f.write_attr("/sph", "p_b", s.p_b());
  f.write_attr("/sph", "eos", std::string("linear"));
  f.write_attr("/sph", "eos_formula", std::string("p = c^2 (rho - rho_ref) + p_b"));
  f.write_attr("/sph", "energy_formula",
               std::string("E = sum_i m u(rho_i), u = c^2 (ln rho + rho_ref/rho) - p_b/rho"));
  for (const SphCase& c : cases) {
    const std::string g = "/sph/" + c.kernel.name;
    f.write(g + "/force", c.force);
    f.write(g + "/density", c.density, {c.density.size()});
    f.write(g + "/density_direct", c.density_direct, {c.density_direct.size()});
    f.write(g + "/energy", std::vector<double>{c.energy}, {1});
    f.write_attr(g, "kernel", c.kernel.name);
    f.write_attr(g, "h", c.kernel.h);
    f.write_attr(g, "r_c", c.kernel.support);
    f.write_attr(g, "w0", c.kernel.w(0.0));
    f.write_attr(g, "density_source",
                 std::string("density: OpenMM (a probe CustomGBForce with the same computed "
                             "values and energy sum_i rho_i sum_k delta(slot_i - k) s_k; rho_i = "
                             "dE/ds_k, an energy parameter derivative, for the particle in slot "
                             "k, 64 particles per evaluation); density_direct: the driver's "
                             "O(N^2) minimum-image sum with its own kernel formula"));
  }
}

std::string sph_notes(const SphSetup& s, const std::vector<SphCase>& cases) {
  std::ostringstream os;  // 6 digits: the exact values are the attributes of /sph
  os << "SPH pressure forces on a jittered simple cubic lattice: " << s.n_side << "^3 = " << s.n()
     << " particles, sites (i + 1/2) dx, dx = " << s.dx << ", periodic cube L = " << s.box_length()
     << ", each coordinate jittered uniformly by +-" << s.jitter
     << " dx (std::mt19937_64(seed), uniform_real_distribution, x, y, z per site, sites in "
        "(ix, iy, iz) order, iz fastest). m = rho_ref dx^3 = "
     << s.mass() << ", rho_ref = " << s.rho_ref << ", c = " << s.c << ", p_b = " << s.p_b()
     << ". OpenMM CustomGBForce (Reference platform, CutoffPeriodic, cut-off = kernel support "
        "r_c = "
     << s.rc()
     << "): computed value rhop = sum_j m W(r_ij) (ParticlePair), rho = rhop + m W(0) "
        "(SingleParticle), energy m [c^2 (ln rho + rho_ref/rho) - p_b/rho] (SingleParticle), so "
        "that -dE/dx_i = -sum_j m^2 (p_i/rho_i^2 + p_j/rho_j^2) grad_i W_ij with p = c^2 (rho - "
        "rho_ref) + p_b. Kernels:";
  for (const SphCase& c : cases) {
    os << " " << c.kernel.name << " (h = " << c.kernel.h << ", W = " << c.kernel.expr
       << ", KC = " << c.kernel.norm << "; OpenMM vs direct sum: densities " << c.density_dev
       << ", energy " << c.energy_dev << " relative);";
  }
  os << " v and omega stored as zero, radius dx/2 (only positions matter).";
  return os.str();
}

refdata::Provenance openmm_provenance(const Options& o, const std::string& notes) {
  refdata::Provenance prov;
  prov.code = "OpenMM";
  prov.code_version = OpenMM::Platform::getOpenMMVersion();
  prov.command = o.command;
  prov.seed = o.seed;
  prov.date = refdata::utc_now();
  prov.notes = notes;
  return prov;
}

void run_sph(const Options& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const SphSetup s = sph_setup_for(o);
  std::printf("SPH pressure: %d^3 = %d particles, dx = %g, L = %g, r_c = %g\n", s.n_side, s.n(),
              s.dx, s.box_length(), s.rc());
  Box box;
  Spheres sp;
  sp.x = jittered_lattice(s, o.seed, box);
  const std::size_t n = sp.x.size();
  sp.v.assign(n, Vec3::Zero());
  sp.omega.assign(n, Vec3::Zero());
  sp.radius.assign(n, 0.5 * s.dx);
  std::vector<SphCase> cases;
  for (const SphKernel::Kind kind : {SphKernel::Kind::kQuintic, SphKernel::Kind::kWendlandC2}) {
    cases.push_back(evaluate_sph(s, make_kernel(kind, s.rc()), box, sp.x));
    const SphCase& c = cases.back();
    double fmax = 0.0;
    Vec3 fsum = Vec3::Zero();
    for (const Vec3& f : c.force) {
      fmax = std::max(fmax, f.norm());
      fsum += f;
    }
    const auto [lo, hi] = std::minmax_element(c.density.begin(), c.density.end());
    std::printf(
        "  %-11s h = %.6f: E = %.17g, max |F| = %.3e, |sum F| = %.3e, rho in [%.6f, %.6f]; "
        "OpenMM vs direct: density %.2e, energy %.2e (%.1f s)\n",
        c.kernel.name.c_str(), c.kernel.h, c.energy, fmax, fsum.norm(), *lo, *hi, c.density_dev,
        c.energy_dev, c.seconds);
    std::fflush(stdout);
  }
  const refdata::Provenance prov = openmm_provenance(o, sph_notes(s, cases));
  const std::string path = o.out_dir + (o.live ? "/openmm_live_sph.h5" : "/openmm_sph_pressure.h5");
  {
    h5::File f(path, h5::File::Mode::kTruncate);
    refdata::write_provenance(f, prov);
    refdata::write_config(f, box, sp);
    write_sph(f, s, cases);
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("wrote %s (%.1f s)\n", path.c_str(), secs);
}

void run_dense(const Options& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const Protocol p = protocol_for(o);
  std::printf("dense packing: N = %d\n", p.n);
  Box box;
  Spheres s;
  s.resize(p.n);  // radius 1, v = omega = 0
  s.x = compress(p, o.seed, box);
  const GapStats g = gap_stats(box, s.x);
  const Results res = evaluate(box, s.x);
  const refdata::Provenance prov = openmm_provenance(o, notes(p, box, g));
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
}

int run(const Options& o) {
  std::printf("sphlub_ref_openmm: OpenMM %s, seed %lld\n",
              OpenMM::Platform::getOpenMMVersion().c_str(), static_cast<long long>(o.seed));
  std::filesystem::create_directories(o.out_dir);
  if (o.dense) run_dense(o);
  if (o.sph) run_sph(o);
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
