// Runs that cannot lose or fake data (issue 18): inputs that used to be accepted and give
// nonsense, errors that were unclear or escaped the error path, output-folder ownership, atomic
// outputs, checked checkpoints, and a step that would let spheres pass through each other. Each
// test failed on the commit before its fix.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <random>
#include <sstream>
#include <string>

#include "core/error.hpp"
#include "io/file_seal.hpp"
#include "io/hdf5_file.hpp"
#include "io/output_files.hpp"
#include "io/scene.hpp"
#include "io/sphere_files.hpp"
#include "setup/build_spheres.hpp"
#include "setup/packing.hpp"
#include "sim/checkpoint.hpp"
#include "sim/fluid_run.hpp"
#include "sim/simulation.hpp"

using namespace sphlub;
namespace fs = std::filesystem;

namespace {

const char* kSheared = R"(
[box]
length = [10.0, 10.0, 10.0]
periodic = [true, true, false]
[walls]
enabled = true
gdot_star = 10.0
[spheres]
phi = 0.3
[[effects]]
type = "lubrication"
[[effects]]
type = "repulsion"
[run]
strain = 0.01
transient_strain = 0.005
[output]
progress = false
)";

const char* kSph = R"(
[box]
length = [5.0, 5.0, 5.0]
periodic = [true, true, false]
[walls]
enabled = true
gdot_star = 10.0
[spheres]
n = 1
[fluid]
enabled = true
dx = 0.5
[run]
strain = 0.01
transient_strain = 0.0
[output]
progress = false
)";

// The InputError that parsing `text` with `sets` and building its Simulation throws.
InputError error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    Scene sc = parse_scene(text, "scene.toml", "", sets);
    if (!sc.fluid.enabled) Simulation sim(sc);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError";
  return InputError("", "", "");
}

void expect_error(const std::string& text, const std::vector<std::string>& sets,
                  const std::string& file, const std::string& key, const std::string& phrase) {
  const InputError e = error_of(text, sets);
  EXPECT_EQ(e.file(), file) << e.what();
  EXPECT_EQ(e.key(), key) << e.what();
  EXPECT_NE(std::string(e.what()).find(phrase), std::string::npos) << e.what();
}

struct TmpDir {
  fs::path path;
  explicit TmpDir(const std::string& tag)
      : path(fs::temp_directory_path() /
             ("sphlub_test_rel_" + tag + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TmpDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string operator/(const std::string& name) const { return (path / name).string(); }
};

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), {}};
}

// Runs the CLI; returns its exit status and leaves stdout + stderr in `out`.
int cli(const std::string& args, std::string& out, const TmpDir& dir) {
  const std::string log = dir / "cli.txt";
  const int rc =
      std::system((std::string(SPHLUB_BINARY) + " " + args + " > " + log + " 2>&1").c_str());
  out = slurp(log);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

}  // namespace

// ---- inputs that were accepted and gave nonsense ----------------------------------------------

TEST(Reliability, NonFiniteNumbersAreRefusedUnlessInfIsAValue) {
  // walls.gdot_star = inf used to give "steps -9223372036854775808" and a run of 0 steps
  expect_error(kSheared, {"walls.gdot_star=inf"}, "--set", "walls.gdot_star", "finite");
  expect_error(kSheared, {"run.strain=inf"}, "--set", "run.strain", "finite");
  expect_error(kSheared, {"spheres.min_gap=inf"}, "--set", "spheres.min_gap", "finite");
  // where infinity means something (never thins, no cap) it stays allowed
  EXPECT_NO_THROW(parse_scene(kSheared, "s", "", {"solvent.gdot_c_star=inf"}));
  EXPECT_NO_THROW(parse_scene(kSph, "s", "", {"fluid.wall_beta_max=inf"}));
}

TEST(Reliability, RunLengthsBeyondTheStepRangeAreRefused) {
  // 1e-34 per step and 1e300 of strain overflowed the step count (0 steps, exit 0)
  expect_error(kSheared, {"integrator.strain_per_step=1e-34"}, "scene.toml", "run.strain", "steps");
  expect_error(kSheared, {"run.strain=1e300", "run.transient_strain=0"}, "scene.toml", "run.strain",
               "at most");
  expect_error(kSheared, {"run.time=1e300"}, "scene.toml", "run.time", "steps");
  // the SPH run's step count from its time-step criteria, the same way
  const InputError e = [] {
    try {
      FluidRun run(parse_scene(kSph, "sph.toml", "", {"run.strain=1e300"}));
    } catch (const InputError& x) {
      return x;
    }
    return InputError("", "", "");
  }();
  EXPECT_EQ(e.key(), "run.strain") << e.what();
}

TEST(Reliability, ATransientAsLongAsTheRunIsRefused) {
  // eta_r = 0 +- 0 with no warning before
  expect_error(kSheared, {"run.transient_strain=0.01"}, "--set", "run.transient_strain",
               "not below");
  expect_error(kSheared, {"run.transient_strain=1e308"}, "--set", "run.transient_strain",
               "not below");
  // a run given in steps: checked once the time step is known
  expect_error(kSheared, {"run.steps=10", "run.transient_strain=0.5"}, "scene.toml",
               "run.transient_strain", "not shorter than the run");
  EXPECT_NO_THROW(Simulation(parse_scene(kSheared, "s", "", {"run.transient_strain=0"})));
}

TEST(Reliability, RadiiOtherThanOneAreRefusedUnderShear) {
  // gdot* = 6 pi eta0 a^2 gdot / F0 takes a = 1: radius 2 silently changed the rate
  expect_error(kSheared, {"spheres.radius=2", "box.length=[20.0, 20.0, 20.0]"}, "scene.toml",
               "spheres.radius", "must be 1");
  // without applied shear radii are free (e.g. a LAMMPS cross-check of polydisperse spheres)
  EXPECT_NO_THROW(Simulation(
      parse_scene(kSheared, "s", "",
                  {"walls.gdot_star=0", "spheres.radius=2", "box.length=[20.0, 20.0, 20.0]",
                   "run.steps=1", "integrator.dt=1e-3"})));
  TmpDir dir("radius");
  {
    std::ofstream f(dir / "r.csv");
    f << "x,y,z,radius,vx,vy,vz,wx,wy,wz\n5,5,5,1.5,0,0,0,0,0,0\n";
  }
  std::string t = kSheared;
  t.replace(t.find("phi = 0.3"), 9, "source = \"csv\"\nfile = \"" + (dir / "r.csv") + "\"");
  expect_error(t, {}, dir / "r.csv", "sphere 1", "must be 1");
}

TEST(Reliability, KeysWithoutEffectInTheModeAreRefused) {
  // the SPH spheres take the fluid's density; spheres.stokes was accepted and ignored
  expect_error(kSph, {"spheres.stokes=0.1"}, "--set", "spheres.stokes", "no effect");
  expect_error(kSph, {"spheres.density=3"}, "--set", "spheres.density", "no effect");
  // and the SPH keys in a lubrication-dynamics scene
  expect_error(std::string(kSheared) + "[fluid]\nenabled = false\ndx = 0.5\n", {}, "scene.toml",
               "fluid.dx", "no effect");
  EXPECT_NO_THROW(parse_scene(std::string(kSheared) + "[fluid]\nenabled = false\n", "s", ""));
}

// ---- errors that were unclear or escaped the error path ---------------------------------------

TEST(Reliability, AHugeBoxIsAnInputErrorBeforeAnyAllocation) {
  // exited 1 with no file or key (the count was computed outside the error path)
  expect_error(kSheared, {"box.length=[1e4, 1e4, 1e4]"}, "scene.toml", "box.length", "more than");
}

TEST(Reliability, FileReadersBoundTheirWork) {
  TmpDir dir("readers");
  // a LAMMPS header of 1e12 atoms ended in std::bad_alloc
  {
    std::ofstream f(dir / "big.data");
    f << "title\n\n1000000000000 atoms\n1 atom types\n0 10 xlo xhi\n0 10 ylo yhi\n0 10 zlo zhi\n"
         "\nAtoms # sphere\n\n1 1 2 1 5 5 5\n";
  }
  try {
    read_lammps_data(dir / "big.data");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("declares 1000000000000 atoms"), std::string::npos)
        << e.what();
  }
  // a directory given as the sphere file said "read error"
  try {
    read_sphere_csv(dir.path.string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
  // many coincident spheres: find_overlaps stored every pair (N^2 / 2)
  const std::size_t n = 100000;
  std::vector<Vec3> x(n, Vec3(5.0, 5.0, 5.0));
  Box box;
  box.length = Vec3(10.0, 10.0, 10.0);
  box.periodic = {true, true, true};
  const auto ov = find_overlaps(box, x, std::vector<double>(n, 1.0), 0.0, 1000);
  EXPECT_EQ(ov.size(), 1000u);
  {
    std::ofstream f(dir / "same.csv");
    f << "x,y,z,radius,vx,vy,vz,wx,wy,wz\n";
    for (std::size_t i = 0; i < n; ++i) f << "5,5,5,1,0,0,0,0,0,0\n";
  }
  std::string t = kSheared;
  t.replace(t.find("phi = 0.3"), 9, "source = \"csv\"\nfile = \"" + (dir / "same.csv") + "\"");
  const InputError e = error_of(t);
  EXPECT_NE(std::string(e.what()).find("1000 overlapping pairs or more"), std::string::npos)
      << e.what();
}

TEST(Reliability, ErrorsNameTheRightSource) {
  // `--set spheres.foo.bar=1` blamed the scene file
  expect_error(kSheared, {"spheres.foo.bar=1"}, "--set", "spheres.foo", "unknown key");
  // an empty scene was reported as a missing run length
  expect_error("  # nothing here\n", {}, "scene.toml", "", "empty");
  // min_gap = 5 was reported under spheres.phi
  expect_error(kSheared, {"spheres.min_gap=5"}, "scene.toml", "spheres.min_gap", "");
  // a folder as the sphere file
  TmpDir dir("dirfile");
  std::string t = kSheared;
  t.replace(t.find("phi = 0.3"), 9, "source = \"csv\"\nfile = \"" + dir.path.string() + "\"");
  const InputError e = error_of(t);
  EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
}

TEST(Reliability, CommandLineErrors) {
  TmpDir dir("cli");
  std::string out;
  // --out "" was labelled <input>; an unknown subcommand said "A subcommand is required"
  EXPECT_EQ(cli("run ld_thinning --out ''", out, dir), 2);
  EXPECT_NE(out.find("--out"), std::string::npos) << out;
  EXPECT_NE(out.find("empty"), std::string::npos) << out;
  EXPECT_EQ(cli("frobnicate", out, dir), 2);
  EXPECT_NE(out.find("unknown command 'frobnicate'"), std::string::npos) << out;
  EXPECT_NE(out.find("run, describe"), std::string::npos) << out;
}

// ---- data safety ------------------------------------------------------------------------------

TEST(Reliability, ARunOwnsItsOutputFolder) {
  TmpDir dir("lock");
  const std::string out_dir = dir / "run";
  {
    const OutputFolderLock first(out_dir);
    try {
      const OutputFolderLock second(out_dir);
      FAIL() << "a second lock on the same folder";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("in use by another sphlub run (pid " +
                                           std::to_string(::getpid()) + ")"),
                std::string::npos)
          << e.what();
    }
    // a second run into the folder is refused (exit 2) and leaves the first's files alone
    std::string out;
    EXPECT_EQ(cli("run ld_thinning --out " + out_dir + " --quiet", out, dir), 2);
    EXPECT_NE(out.find("in use by another sphlub run"), std::string::npos) << out;
    EXPECT_FALSE(fs::exists(out_dir + "/summary.json"));
  }
  // released with its holder: the folder is free again
  EXPECT_NO_THROW(OutputFolderLock again(out_dir));
}

TEST(Reliability, OutputFilesAppearWholeOrNotAtAll) {
  TmpDir dir("atomic");
  const std::string path = dir / "summary.json";
  write_file_atomic(path, "old");
  write_file_atomic(path, "new contents");
  EXPECT_EQ(slurp(path), "new contents");
  EXPECT_FALSE(fs::exists(temporary_name(path)));
  // a target that cannot be written leaves the old file untouched and no temporary behind
  fs::create_directories(dir / "locked");
  EXPECT_THROW(write_file_atomic(dir / "locked/missing_dir/x.json", "x"), InputError);
}

TEST(Reliability, AStoppedRunSaysSoInItsSummary) {
  TmpDir dir("stopped");
  std::string out;
  // the LD summary showed the planned step count only
  EXPECT_EQ(cli("run ld_thinning --out " + (dir / "r") +
                    " --quiet --set run.strain=0.02 --set run.transient_strain=0 "
                    "--set box.length=[8.0,8.0,8.0] --stop-after 50",
                out, dir),
            0)
      << out;
  const nlohmann::json s = nlohmann::json::parse(slurp(dir / "r/summary.json"));
  EXPECT_EQ(s["run"]["steps_done"], 50) << s["run"];
  EXPECT_EQ(s["run"]["interrupted"], true) << s["run"];
  EXPECT_GT(s["run"]["steps"].get<long>(), 50) << s["run"];
}

// summary.json has one layout for every mode (issue 16): the same top-level keys, the same keys
// in `run`, `particles` and (sheared spheres) `rheology`, the mode's own section.
TEST(Summary, OneSchemaForEveryMode) {
  TmpDir dir("schema");
  std::string out;
  const std::vector<std::pair<std::string, std::string>> runs = {
      {"lubrication_dynamics",
       "run ld_thinning --quiet --set run.strain=0.02 --set run.transient_strain=0 "
       "--set box.length=[8.0,8.0,8.0]"},
      {"sph_fluid", "run sph_couette --quiet --set run.steps=4"},
      {"sph_suspension",
       "run sph_suspension --quiet --set box.length=[7.0,7.0,7.0] --set spheres.phi=0.2 "
       "--set spheres.min_gap=0.1 --set run.steps=4 --set run.transient_strain=0"}};
  std::vector<nlohmann::json> sums;
  for (const auto& [mode, cmd] : runs) {
    const std::string o = dir / mode;
    ASSERT_EQ(cli(cmd + " --out " + o, out, dir), 0) << out;
    sums.push_back(nlohmann::json::parse(slurp(o + "/summary.json")));
    const nlohmann::json& j = sums.back();
    EXPECT_EQ(j["schema"], "sphlub-summary/2");
    EXPECT_EQ(j["mode"], mode);
    EXPECT_EQ(j["run"]["steps_done"], j["run"]["steps"]) << mode;
    EXPECT_TRUE(j.contains(mode == "lubrication_dynamics" ? "lubrication_dynamics" : "sph"));
    EXPECT_TRUE(j["describe"]["sections"].is_object()) << mode;
  }
  auto keys = [](const nlohmann::json& j) {
    std::vector<std::string> k;
    for (const auto& [key, v] : j.items())
      if (key != "lubrication_dynamics" && key != "sph") k.push_back(key);
    return k;
  };
  for (const nlohmann::json& j : sums) {
    EXPECT_EQ(keys(j), keys(sums[0])) << j["mode"];
    for (const char* sec : {"run", "particles"}) EXPECT_EQ(keys(j[sec]), keys(sums[0][sec]));
  }
  EXPECT_TRUE(sums[1]["rheology"].is_null());  // the fluid alone has no spheres
  EXPECT_EQ(keys(sums[2]["rheology"]), keys(sums[0]["rheology"]));
  EXPECT_GT(sums[0]["particles"]["spheres"].get<long>(), 10);
  EXPECT_GT(sums[2]["particles"]["sphere_boundary"].get<long>(), 0);
  EXPECT_EQ(sums[1]["particles"]["spheres"], 0);
}

TEST(Reliability, PlotKeepsItsScriptInAPrivateFolder) {
  // the script used to go to $TMPDIR/sphlub_plot_run_<pid>.py, a name anyone could plant a
  // symlink at; now it lives in a mkdtemp folder that is removed afterwards
  if (!fs::exists("/usr/bin/python3")) GTEST_SKIP() << "no /usr/bin/python3";
  TmpDir dir("plot");
  fs::create_directories(dir / "tmp");
  std::string out;
  cli("run ld_thinning --out " + (dir / "r") +
          " --quiet --set run.strain=0.01 --set run.transient_strain=0 "
          "--set box.length=[8.0,8.0,8.0]",
      out, dir);
  const std::string env = "TMPDIR=" + (dir / "tmp") + " ";
  // (the plot itself may fail without matplotlib; the folder must go either way)
  std::system((env + SPHLUB_BINARY + " plot " + (dir / "r") + " --out " + (dir / "png") +
               " > /dev/null 2>&1")
                  .c_str());
  EXPECT_TRUE(fs::is_empty(dir / "tmp")) << "the private folder was not removed";
}

// ---- the integrator -----------------------------------------------------------------------------

namespace {

// Two spheres on a head-on course along x at relative speed `speed`, surface gap `gap` (csv
// with velocities), no walls, dt = 1e-3; `effects` are the scene's [[effects]] tables.
std::string head_on_scene(const TmpDir& dir, double speed, double gap, const std::string& effects) {
  {
    std::ofstream f(dir / "pair.csv");
    f << "x,y,z,radius,vx,vy,vz,wx,wy,wz\n";
    f << "4,6,6,1," << 0.5 * speed << ",0,0,0,0,0\n"
      << 6.0 + gap << ",6,6,1," << -0.5 * speed << ",0,0,0,0,0\n";
  }
  return "[box]\nlength = [12.0, 12.0, 12.0]\n[spheres]\nsource = \"csv\"\nfile = \"" +
         (dir / "pair.csv") + "\"\nvelocities = \"file\"\n" + effects +
         "[integrator]\ndt = 1e-3\n[run]\nsteps = 20\n[output]\nprogress = false\n";
}

const char* kLubRep = "[[effects]]\ntype = \"lubrication\"\n[[effects]]\ntype = \"repulsion\"\n";

std::string run_until_error(const std::string& text) {
  Simulation sim(parse_scene(text, "pair.toml", ""));
  try {
    for (int k = 0; k < 20; ++k) sim.step();
  } catch (const SimulationError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Reliability, SpheresThatPassThroughEachOtherStopTheRun) {
  TmpDir dir("headon");
  // relative speed 3000 a/t0 at gap 1 a with dt = 1e-3: each sphere moved 1.5 a in the first
  // step, before any contact was near, and the pair passed through itself; the run exited 0
  std::string e = run_until_error(head_on_scene(dir, 3000.0, 1.0, kLubRep));
  EXPECT_NE(e.find("more than its radius"), std::string::npos) << e;
  // without any effect nothing keeps them apart: the overlap itself stops the run
  e = run_until_error(head_on_scene(dir, 200.0, 0.1, ""));
  EXPECT_NE(e.find("overlap"), std::string::npos) << e;
  // the CLI exits 3 with that message
  std::string out;
  {
    std::ofstream f(dir / "pair.toml");
    f << head_on_scene(dir, 3000.0, 1.0, kLubRep);
  }
  EXPECT_EQ(cli("run " + (dir / "pair.toml") + " --out " + (dir / "r") + " --quiet", out, dir), 3);
  EXPECT_NE(out.find("more than its radius"), std::string::npos) << out;
  // a fast approach that the lubrication can stop is stopped as before (gap 0.1 a, 3000 a/t0)
  EXPECT_EQ(run_until_error(head_on_scene(dir, 3000.0, 0.1, kLubRep)), "");
}

TEST(Reliability, AStepLongerThanARadiusIsRefused) {
  TmpDir dir("long_step");
  // far apart (no contact limits the step), one step of dt moves each sphere 2 a
  {
    std::ofstream f(dir / "pair.csv");
    f << "x,y,z,radius,vx,vy,vz,wx,wy,wz\n2,2,2,1,2000,0,0,0,0,0\n7,7,7,1,0,0,0,0,0,0\n";
  }
  const std::string text =
      "[box]\nlength = [10.0, 10.0, 10.0]\n[spheres]\nsource = \"csv\"\n"
      "file = \"" +
      (dir / "pair.csv") +
      "\"\nvelocities = \"file\"\n"
      "[[effects]]\ntype = \"repulsion\"\n[integrator]\ndt = 1e-3\n"
      "[run]\nsteps = 2\n";
  Simulation sim(parse_scene(text, "far.toml", ""));
  try {
    sim.step();
    FAIL();
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("more than its radius"), std::string::npos) << e.what();
  }
}

TEST(Reliability, SubStepLimitsComeFromTheEffectsThatActOnWalls) {
  // a sphere at rest 1e-4 a from a wall: the stiff wall repulsion (tau^-1 = 1e-3 a) splits the
  // step when it acts on walls; with wall lubrication and repulsion both turned off nothing acts
  // there and the wall must not shorten the step
  auto substeps = [](bool walls) {
    TmpDir dir(walls ? "wall_on" : "wall_off");
    {
      std::ofstream f(dir / "one.csv");
      f << "x,y,z,radius,vx,vy,vz,wx,wy,wz\n5,5,1.0001,1,0,0,0,0,0,0\n";
    }
    const std::string w = walls ? "true" : "false";
    const std::string text =
        "[box]\nlength = [10.0, 10.0, 10.0]\nperiodic = [true, true, false]\n[walls]\n"
        "enabled = true\ngdot_star = 0\n[spheres]\nsource = \"csv\"\nfile = \"" +
        (dir / "one.csv") + "\"\nvelocities = \"file\"\n[[effects]]\ntype = \"lubrication\"\n" +
        "walls = " + w + "\n[[effects]]\ntype = \"repulsion\"\ntau_inv = 1e-3\nwalls = " + w +
        "\n[integrator]\ndt = 1e-2\n[run]\nsteps = 1\n";
    Simulation sim(parse_scene(text, "wall.toml", ""));
    return sim.step().substeps;
  };
  EXPECT_GT(substeps(true), 1);
  EXPECT_EQ(substeps(false), 1);
}

// ---- checkpoints are checked on load ------------------------------------------------------------

namespace {

Scene checkpoint_scene(const std::vector<std::string>& sets = {}) {
  return parse_scene(R"(
[box]
length = [8.0, 8.0, 8.0]
periodic = [true, true, false]
[walls]
enabled = true
gdot_star = 10.0
[spheres]
phi = 0.3
[[effects]]
type = "lubrication"
[[effects]]
type = "repulsion"
[run]
steps = 40
transient_strain = 0.0
[output]
progress = false
)",
                     "ckpt.toml", "", sets);
}

std::string load_error(const std::string& path) {
  try {
    restart_from_checkpoint(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Reliability, CheckpointsAreCheckedOnLoad) {
  TmpDir dir("ckpt");
  const std::string path = dir / "c.h5";
  // a run stopped after 10 of its 40 steps
  auto stopped = [](const Scene& sc, Spheres sp) {
    auto sim = std::make_unique<Simulation>(sc, std::move(sp));
    sim->set_stop(nullptr, 10);
    sim->run(nullptr);
    return sim;
  };
  const Scene sc = checkpoint_scene();
  write_checkpoint(path, *stopped(sc, build_spheres(sc)));
  EXPECT_EQ(load_error(path), "");  // the genuine one loads
  {
    // two spheres at one position
    auto sim = stopped(sc, build_spheres(sc));
    sim->spheres().x[1] = sim->spheres().x[0];
    write_checkpoint(path, *sim);
    EXPECT_NE(load_error(path).find("overlap"), std::string::npos) << load_error(path);
  }
  for (double steps : {1e15, -3.0}) {
    // a step counter outside the run
    auto sim = stopped(sc, build_spheres(sc));
    sim->set_clock(static_cast<long>(steps), 0.0, true, static_cast<long>(steps));
    write_checkpoint(path, *sim);
    EXPECT_NE(load_error(path).find("/clock/steps"), std::string::npos) << load_error(path);
  }
  {
    // sphere data from another scene (phi 0.2) under this scene's text (phi 0.3)
    write_checkpoint(path, *stopped(sc, build_spheres(checkpoint_scene({"spheres.phi=0.2"}))));
    EXPECT_NE(load_error(path).find("do not belong together"), std::string::npos)
        << load_error(path);
  }
  {
    // a sphere outside the box
    auto sim = stopped(sc, build_spheres(sc));
    sim->spheres().x[0].x() = 100.0;
    write_checkpoint(path, *sim);
    EXPECT_NE(load_error(path).find("outside the scene's box"), std::string::npos)
        << load_error(path);
  }
  for (const char* attr : {"format", "mode"}) {
    // a variable-length string where checkpoints store fixed-length ones (issue 18: reading a
    // corrupt variable-length string's heap reference can crash libhdf5 itself): refused unread
    write_checkpoint(path, *stopped(sc, build_spheres(sc)));
    {
      h5::File f(path, h5::File::Mode::kReadWrite);
      EXPECT_FALSE(f.attr_is_variable_string("/", attr));
      const std::string value = f.read_attr_string("/", attr, false);
      f.write_attr("/", attr, value);  // the same text, variable-length
      EXPECT_TRUE(f.attr_is_variable_string("/", attr));
    }
    seal_file(path);  // as if sphlub had written it so
    const std::string e = load_error(path);
    EXPECT_NE(e.find(std::string("'") + attr + "'"), std::string::npos) << e;
    EXPECT_NE(e.find("variable-length"), std::string::npos) << e;
  }
}

TEST(Reliability, CorruptCheckpointsFoundByTheFuzzerAreInputErrors) {
  // fuzz/ (scripts/fuzz.sh) found these: array shapes beyond the stored data (std::bad_alloc,
  // std::length_error, exit 1), attributes or strings of more than one element read into one
  // (stack and heap buffer overflows, exit 139), and run_vector_empty.h5 (2026-12-23):
  // /run/wall_impulse with 0 values where a 3-vector belongs (std::out_of_range, exit 1). Each
  // must be a plain input error from the reader it is a case for, so each is sealed afresh here
  // (io/file_seal.hpp) to get past the checksum; unsealed, the checksum refuses it first.
  // The format-1 files were upgraded by tests/data/bad_checkpoints/upgrade_format.py (their
  // 'format' fixed-length) so that each still reaches its reader; attr_vlen_array.h5 now stops
  // earlier: a variable-length string is refused unread.
  const fs::path dir = fs::path(SPHLUB_SOURCE_DIR) / "tests/data/bad_checkpoints";
  TmpDir tmp("bad_checkpoints");
  int n = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".h5") continue;  // upgrade_format.py
    ++n;
    EXPECT_NE(load_error(entry.path().string()).find("checksum"), std::string::npos)
        << entry.path().filename();
    const std::string copy = tmp / entry.path().filename().string();
    fs::copy_file(entry.path(), copy, fs::copy_options::overwrite_existing);
    seal_file(copy);
    const std::string e = load_error(copy);
    EXPECT_NE(e, "") << entry.path().filename();
    EXPECT_EQ(e.find("checksum"), std::string::npos) << entry.path().filename() << ": " << e;
  }
  EXPECT_EQ(n, 7);
}

// Files on which libhdf5 itself misbehaves (found by fuzz/fuzz_checkpoint.cpp behind a fresh
// seal): hdf5_metadata_huge_alloc.h5 makes H5C_protect ask for 1.8e19 bytes,
// hdf5_attr_exists_overread.h5 makes H5Aexists_by_name read past a heap buffer (ASan). No check
// in sphlub's readers can come before those calls; the seal does: unsealed they are refused
// before libhdf5 reads a byte. (They are never resealed here.)
TEST(Reliability, FilesThatCrashLibhdf5AreRefusedByTheSeal) {
  const fs::path dir = fs::path(SPHLUB_SOURCE_DIR) / "tests/data/hdf5_internal";
  int n = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    ++n;
    const std::string e = load_error(entry.path().string());
    EXPECT_NE(e.find("checksum"), std::string::npos) << entry.path().filename() << ": " << e;
  }
  EXPECT_EQ(n, 2);
}

// The seal refuses any change to a checkpoint's bytes: one byte altered anywhere after the user
// block, a truncation, bytes appended, a torn or missing seal; the genuine file loads.
TEST(Reliability, SealedCheckpointsRefuseAlteredBytes) {
  TmpDir dir("sealed");
  const std::string path = dir / "sealed.h5";
  const Scene sc = load_scene("ld_thinning", {"box.length=[6.0, 6.0, 6.0]", "spheres.n=8"});
  Simulation sim(sc);
  write_checkpoint(path, sim);
  EXPECT_EQ(load_error(path), "");
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream o;
    o << in.rdbuf();
    bytes = o.str();
  }
  ASSERT_GT(bytes.size(), kSealBytes + 1000);
  auto write = [&](const std::string& b) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(b.data(), static_cast<std::streamsize>(b.size()));
  };
  std::mt19937_64 rng(5);
  for (int k = 0; k < 20; ++k) {
    std::string b = bytes;
    const std::size_t at = kSealBytes + rng() % (bytes.size() - kSealBytes);
    b[at] = static_cast<char>(b[at] ^ (1 + rng() % 255));
    write(b);
    EXPECT_NE(load_error(path).find("checksum"), std::string::npos) << at;
  }
  write(bytes.substr(0, bytes.size() - 7));
  EXPECT_NE(load_error(path).find("truncated"), std::string::npos) << load_error(path);
  write(bytes + "extra");
  EXPECT_NE(load_error(path).find("extended"), std::string::npos) << load_error(path);
  {
    std::string b = bytes;
    b[30] = 'z';  // inside the seal's lines
    write(b);
    EXPECT_NE(load_error(path).find("checksum"), std::string::npos) << load_error(path);
  }
  write(bytes.substr(kSealBytes));  // the bare HDF5 file: no seal
  EXPECT_NE(load_error(path).find("no sphlub seal"), std::string::npos) << load_error(path);
  write(bytes);
  EXPECT_EQ(load_error(path), "");
}
