// sphlub_ref_lammps: makes the LAMMPS cross-check reference files (data/reference/lammps_*.h5).
//
// For each configuration it
//  1. builds a random packing in LAMMPS: random insertion in a dilute box, compression with
//     `fix deform` under a soft pair potential (`pair_style soft`, prefactor ramped, `fix
//     nve/limit` + `fix viscous`) on a diameter 2a + 2e-4 a, then `minimize`; wall-bounded boxes
//     (boundary p p f) are compressed in x and y only, `fix wall/harmonic` keeping the centres
//     >= a + 2e-4 a from the walls;
//  2. brings some nearest-neighbour pairs to gaps log-uniform in [1e-4, 1e-2] a (a move is kept
//     only if no gap of the two spheres falls below 1e-4 a) and gives every sphere a random
//     velocity and angular velocity, uniform in [-1, 1] per component;
//  3. evaluates `pair_style lubricate` (mu = 1, units lj, `run 0`) for the squeeze term alone
//     (flaglog = 0) and for flaglog = 1 (sphlub's `ball_melrose`), each with two floor/cut-off
//     settings, flagfld = 0 (no far-field drag), and stores the per-atom forces and torques;
//  4. lists the neighbour pairs within two centre-distance cut-offs with `pair_style zero`,
//     `compute property/local patom1 patom2` and `compute pair/local dist`.
// The LAMMPS formula and the pitfalls avoided here are in shared/docs/reference-codes.md.
// LAMMPS calls exit() on any error, so this runs as its own process; its log goes to a file in
// the system temp directory, printed at start.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "reference/brute_force_pairs.hpp"
#include "reference/drivers/lammps_session.hpp"
#include "reference/ref_data.hpp"

using namespace sphlub;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct ConfigSpec {
  std::string name;
  double phi;
  int n;
  bool walls;  // boundary p p f with walls at z = 0, Lz; else fully periodic cube
  double lz;   // box height for walls
};

// The lubricate settings: centre-distance inner cut-off (floor) and outer cut-off, a = 1.
struct LubSetting {
  std::string name;
  std::string model;  // sphlub model name
  int flaglog;
  double h_min, h_cut;
};

const std::vector<LubSetting> kSettings = {
    {"squeeze_hmin1e-4_hcut0.5", "squeeze", 0, 1e-4, 0.5},
    {"squeeze_hmin1e-3_hcut0.9", "squeeze", 0, 1e-3, 0.9},
    {"ball_melrose_hmin1e-4_hcut0.5", "ball_melrose", 1, 1e-4, 0.5},
    {"ball_melrose_hmin1e-3_hcut0.9", "ball_melrose", 1, 1e-3, 0.9},
};
const std::vector<double> kPairCutoffs = {2.5, 3.0};

std::string num(double v) {
  return lammps_number(v);
}

Box box_of(const ConfigSpec& c) {
  Box b;
  const double volume = c.n * 4.0 / 3.0 * kPi / c.phi;
  if (c.walls) {
    const double l = std::sqrt(volume / c.lz);
    b.length = Vec3(l, l, c.lz);
    b.periodic = {true, true, false};
  } else {
    const double l = std::cbrt(volume);
    b.length = Vec3(l, l, l);
  }
  return b;
}

// Step 1: compress a random dilute placement to the target box with a soft potential.
void build_packing(LammpsSession& lmp, const ConfigSpec& c, const Box& box, std::int64_t seed) {
  const double dilute = c.walls ? std::sqrt(c.phi / 0.05) : std::cbrt(c.phi / 0.05);
  const double lx0 = box.length.x() * std::max(dilute, 1.0);
  const double lz0 = c.walls ? box.length.z() : lx0;
  lmp.cmd("units lj");
  lmp.cmd("atom_style sphere");
  lmp.cmd("atom_modify map array");  // lammps_scatter_atoms needs the ID -> index map
  lmp.cmd(c.walls ? "boundary p p f" : "boundary p p p");
  lmp.cmd("comm_modify vel yes");
  lmp.cmd("neighbor 0.3 bin");
  lmp.cmd("neigh_modify every 1 delay 0 check yes");
  lmp.cmd("region box block 0 " + num(lx0) + " 0 " + num(lx0) + " 0 " + num(lz0));
  lmp.cmd("create_box 1 box");
  if (c.walls) {
    lmp.cmd("region inner block INF INF INF INF 1.01 " + num(lz0 - 1.01));
    lmp.cmd("create_atoms 1 random " + std::to_string(c.n) + " " +
            std::to_string(seed % 900000 + 1) + " inner");
  } else {
    lmp.cmd("create_atoms 1 random " + std::to_string(c.n) + " " +
            std::to_string(seed % 900000 + 1) + " NULL");
  }
  lmp.cmd("set type 1 diameter 2.0");
  lmp.cmd("set type 1 density 1.0");
  lmp.cmd("pair_style soft 2.0002");
  lmp.cmd("pair_coeff * * 0.0");
  lmp.cmd("variable amp equal ramp(1.0,200.0)");
  lmp.cmd("fix grow all adapt 1 pair soft a * * v_amp");
  lmp.cmd("fix move all nve/limit 0.02");
  lmp.cmd("fix damp all viscous 2.0");
  if (c.walls) {
    lmp.cmd("fix wall all wall/harmonic zlo EDGE 200.0 1.0 1.0002 zhi EDGE 200.0 1.0 1.0002");
    lmp.cmd("fix_modify wall energy yes");
    lmp.cmd("fix shrink all deform 1 x final 0 " + num(box.length.x()) + " y final 0 " +
            num(box.length.y()));
  } else {
    const std::string l = num(box.length.x());
    lmp.cmd("fix shrink all deform 1 x final 0 " + l + " y final 0 " + l + " z final 0 " + l);
  }
  lmp.cmd("timestep 0.005");
  lmp.cmd("run 20000");
  lmp.cmd("unfix shrink");
  lmp.cmd("run 5000");
  lmp.cmd("unfix grow");
  lmp.cmd("unfix move");
  lmp.cmd("unfix damp");
  lmp.cmd("pair_coeff * * 200.0");
  lmp.cmd("min_style cg");
  lmp.cmd("minimize 0.0 1e-12 20000 200000");
}

double pair_gap(const Box& box, const Spheres& s, int i, int j) {
  return box.min_image(s.x[i] - s.x[j]).norm() - s.radius[i] - s.radius[j];
}

// Smallest sphere-sphere gap (and sphere-wall gap if walls).
double min_gap(const Box& box, const Spheres& s, bool walls) {
  double g = 1e300;
  for (const IndexPair& p : brute_force_pairs(box, s.x, 2.5))
    g = std::min(g, pair_gap(box, s, p.i, p.j));
  if (walls)
    for (std::size_t i = 0; i < s.size(); ++i)
      g = std::min({g, s.x[i].z() - 1.0, box.length.z() - s.x[i].z() - 1.0});
  return g;
}

// Step 2: near-contact pairs and random velocities. Returns the number of pairs brought close.
int set_near_contacts(const Box& box, Spheres& s, bool walls, std::mt19937_64& rng) {
  const std::vector<IndexPair> pairs = brute_force_pairs(box, s.x, 2.02);
  std::vector<std::vector<int>> nb(s.size());
  for (const IndexPair& p : pairs) {
    nb[p.i].push_back(p.j);
    nb[p.j].push_back(p.i);
  }
  std::vector<char> used(s.size(), 0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int moved = 0;
  for (const IndexPair& p : pairs) {
    if (used[p.i] || used[p.j] || u01(rng) > 0.3) continue;
    const double target = std::pow(10.0, -4.0 + 2.0 * u01(rng));
    const double gap = pair_gap(box, s, p.i, p.j);
    if (gap <= target) continue;
    const Vec3 xi = s.x[p.i], xj = s.x[p.j];
    const Vec3 n = box.min_image(xi - xj).normalized();
    s.x[p.i] = xi - 0.5 * (gap - target) * n;
    s.x[p.j] = xj + 0.5 * (gap - target) * n;
    bool ok = true;
    for (int k : {p.i, p.j}) {
      for (int m : nb[k])
        if (m != p.i + p.j - k && pair_gap(box, s, k, m) < 1e-4) ok = false;
      if (walls && (s.x[k].z() < 1.0001 || s.x[k].z() > box.length.z() - 1.0001)) ok = false;
    }
    if (!ok) {
      s.x[p.i] = xi;
      s.x[p.j] = xj;
      continue;
    }
    used[p.i] = used[p.j] = 1;
    ++moved;
  }
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < s.size(); ++i) {
    s.x[i] = box.wrap(s.x[i]);
    s.v[i] = Vec3(u(rng), u(rng), u(rng));
    s.omega[i] = Vec3(u(rng), u(rng), u(rng));
  }
  return moved;
}

// Step 3: lubricate forces and torques for one setting.
void lubricate(LammpsSession& lmp, const LubSetting& st, std::vector<Vec3>& f,
               std::vector<Vec3>& t) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "pair_style lubricate 1.0 %d 0 %.17g %.17g", st.flaglog,
                2.0 + st.h_min, 2.0 + st.h_cut);
  lmp.cmd(buf);
  lmp.cmd("pair_coeff * *");
  lmp.cmd("run 0");
  f = to_vec3(lmp.gather("f", 3));
  t = to_vec3(lmp.gather("torque", 3));
}

// Step 4: neighbour pairs within centre distance rc, as LAMMPS's half list reports them.
refdata::PairList list_pairs(LammpsSession& lmp, double rc) {
  lmp.cmd("pair_style zero " + num(rc));
  lmp.cmd("pair_coeff * *");
  lmp.cmd("compute plist all property/local patom1 patom2");
  lmp.cmd("compute pdist all pair/local dist");
  lmp.cmd("run 0");
  void* h = lmp.handle();
  const int rows_ids =
      *static_cast<int*>(lammps_extract_compute(h, "plist", LMP_STYLE_LOCAL, LMP_SIZE_ROWS));
  const int rows_d =
      *static_cast<int*>(lammps_extract_compute(h, "pdist", LMP_STYLE_LOCAL, LMP_SIZE_ROWS));
  if (rows_ids != rows_d) {
    std::cerr << "sphlub_ref_lammps: property/local and pair/local differ in rows\n";
    std::exit(1);
  }
  auto** ids =
      static_cast<double**>(lammps_extract_compute(h, "plist", LMP_STYLE_LOCAL, LMP_TYPE_ARRAY));
  auto* dist =
      static_cast<double*>(lammps_extract_compute(h, "pdist", LMP_STYLE_LOCAL, LMP_TYPE_VECTOR));
  std::vector<std::pair<IndexPair, double>> rows;
  for (int k = 0; k < rows_ids; ++k) {
    const int a = static_cast<int>(ids[k][0]) - 1, b = static_cast<int>(ids[k][1]) - 1;
    rows.push_back({{std::min(a, b), std::max(a, b)}, dist[k]});
  }
  std::sort(rows.begin(), rows.end(),
            [](const auto& p, const auto& q) { return p.first < q.first; });
  lmp.cmd("uncompute plist");
  lmp.cmd("uncompute pdist");
  refdata::PairList out;
  out.cutoff = rc;
  for (const auto& r : rows) {
    out.ij.push_back(r.first);
    out.dist.push_back(r.second);
  }
  return out;
}

std::string setting_name(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "rc%.3g", v);
  return buf;
}

void make_file(const ConfigSpec& c, std::int64_t seed, const std::string& out_dir,
               const std::string& command, const std::string& log) {
  std::cout << "== " << c.name << ": phi " << c.phi << ", N " << c.n
            << (c.walls ? ", walls (p p f)" : ", periodic") << ", seed " << seed << std::endl;
  LammpsSession lmp("sphlub_ref_lammps", log);
  Box box = box_of(c);
  build_packing(lmp, c, box, seed);
  // The box exactly as LAMMPS holds it, origin moved to 0.
  double lo[3], hi[3], xy, yz, xz;
  int per[3], changed;
  lammps_extract_box(lmp.handle(), lo, hi, &xy, &yz, &xz, per, &changed);
  box.length = Vec3(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
  Spheres s;
  s.x = to_vec3(lmp.gather("x", 3));
  for (Vec3& x : s.x) x -= Vec3(lo[0], lo[1], lo[2]);
  const std::size_t n = s.x.size();
  s.v.assign(n, Vec3::Zero());
  s.omega.assign(n, Vec3::Zero());
  s.radius.assign(n, 1.0);
  s.mass.assign(n, 1.0);
  s.inertia.assign(n, 0.4);
  std::cout << "  packed: min gap " << min_gap(box, s, c.walls) << " a" << std::endl;
  std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
  const int moved = set_near_contacts(box, s, c.walls, rng);
  const double g = min_gap(box, s, c.walls);
  std::cout << "  " << moved << " pairs set to gaps in [1e-4, 1e-2] a; min gap " << g << " a"
            << std::endl;
  if (!(g > 0.0)) {
    std::cerr << "sphlub_ref_lammps: packing has overlaps (min gap " << g << ")\n";
    std::exit(1);
  }
  if (c.walls) lmp.cmd("unfix wall");  // its forces would add to the pair forces gathered below
  std::vector<Vec3> x_lammps = s.x;
  for (Vec3& x : x_lammps) x += Vec3(lo[0], lo[1], lo[2]);
  lmp.scatter("x", 3, flatten(x_lammps));
  lmp.scatter("v", 3, flatten(s.v));
  lmp.scatter("omega", 3, flatten(s.omega));

  const std::string path = out_dir + "/lammps_" + c.name + ".h5";
  h5::File f(path, h5::File::Mode::kTruncate);
  refdata::Provenance prov;
  prov.code = "LAMMPS";
  prov.code_version = std::to_string(lmp.version()) + " (Debian 12 package liblammps0)";
  prov.command = command;
  prov.seed = seed;
  prov.date = refdata::utc_now();
  prov.notes =
      "packing: pair soft 2.0002 compression (fix deform, nve/limit, viscous) + minimize; " +
      std::to_string(moved) +
      " nearest pairs set to gaps log-uniform in [1e-4,1e-2] a; v, omega uniform [-1,1]; forces "
      "by pair_style lubricate mu=1 flagfld=0, units lj, run 0; pairs by pair_style zero + "
      "compute property/local patom1 patom2 + pair/local dist";
  refdata::write_provenance(f, prov);
  refdata::write_config(f, box, s);
  for (const LubSetting& st : kSettings) {
    std::vector<Vec3> force, torque;
    lubricate(lmp, st, force, torque);
    const std::string gname = "/lubrication/" + st.name;
    f.write(gname + "/force", force);
    f.write(gname + "/torque", torque);
    f.write_attr(gname, "model", st.model);
    f.write_attr(gname, "h_min", st.h_min);
    f.write_attr(gname, "h_cut", st.h_cut);
    char buf[128];
    std::snprintf(buf, sizeof buf, "pair_style lubricate 1.0 %d 0 %.17g %.17g", st.flaglog,
                  2.0 + st.h_min, 2.0 + st.h_cut);
    f.write_attr(gname, "reference_settings", std::string(buf));
  }
  for (double rc : kPairCutoffs) {
    const refdata::PairList pl = list_pairs(lmp, rc);
    refdata::write_pairs(f, setting_name(rc), pl);
    std::cout << "  " << pl.ij.size() << " pairs within r < " << rc << std::endl;
  }
  std::cout << "  wrote " << path << std::endl;
}

[[noreturn]] void usage(const std::string& why) {
  std::cerr << "sphlub_ref_lammps: " << why
            << "\nusage: sphlub_ref_lammps [--seed N|random] [--live] --out-dir DIR\n"
               "  writes lammps_<config>.h5 into DIR (the stored set, or with --live a small "
               "set)\n";
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  std::string out_dir, seed_arg = "20261216", command;
  bool live = false;
  for (int k = 0; k < argc; ++k) {
    if (k) command += ' ';
    command += argv[k];
  }
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--live") {
      live = true;
    } else if ((a == "--seed" || a == "--out-dir") && k + 1 < argc) {
      (a == "--seed" ? seed_arg : out_dir) = argv[++k];
    } else {
      usage("unknown argument '" + a + "'");
    }
  }
  if (out_dir.empty()) usage("--out-dir is required");
  std::int64_t seed = 0;
  if (seed_arg == "random") {
    seed = static_cast<std::int64_t>(std::random_device{}() % 100000000);
  } else {
    try {
      seed = std::stoll(seed_arg);
    } catch (...) {
      usage("--seed must be an integer or 'random', got '" + seed_arg + "'");
    }
  }
  std::filesystem::create_directories(out_dir);
  const std::string log = (std::filesystem::temp_directory_path() /
                           ("sphlub_ref_lammps_" + std::to_string(seed) + ".log"))
                              .string();
  std::cout << "sphlub_ref_lammps: seed " << seed << ", LAMMPS log " << log << std::endl;
  const std::vector<ConfigSpec> stored = {
      {"periodic_phi0.10_n200", 0.10, 200, false, 0},
      {"periodic_phi0.30_n1000", 0.30, 1000, false, 0},
      {"periodic_phi0.45_n2000", 0.45, 2000, false, 0},
      {"walls_phi0.30_n500", 0.30, 500, true, 10.0},
      {"walls_phi0.45_n1000", 0.45, 1000, true, 12.0},
  };
  const std::vector<ConfigSpec> small = {
      {"live_periodic_phi0.30_n200", 0.30, 200, false, 0},
      {"live_walls_phi0.45_n300", 0.45, 300, true, 8.0},
  };
  std::int64_t k = 0;
  for (const ConfigSpec& c : live ? small : stored)
    make_file(c, seed + 1000 * k++, out_dir, command, log);
  return 0;
}
