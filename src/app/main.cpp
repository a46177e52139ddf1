// sphlub command-line interface: run, describe, forces, validate.
#include <fmt/format.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "core/error.hpp"
#include "io/output_files.hpp"
#include "sim/checkpoint.hpp"
#include "sim/fluid_run.hpp"
#include "sim/report.hpp"
#include "sim/simulation.hpp"
#include "sim/trajectory.hpp"
#include "validation/validation.hpp"

using namespace sphlub;

namespace sphlub {
const char* embedded_plot_script();  // generated from scripts/plot_run.py
}

namespace {

// Set by SIGINT/SIGTERM: the run stops after the current step, writes a checkpoint and its
// outputs, and exits with 128 + the signal number.
volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_stop_signal(int sig) {
  g_stop_signal = sig;
}

struct RunOptions {
  std::string scene, out_dir, restart;
  std::vector<std::string> sets;
  bool quiet = false;
  long checkpoint_every = 0, stop_after = 0;
};

// What `run` prints for an SPH scene (the fluid alone or the suspension).
void print_fluid_result(const FluidRun& run, const FluidRunResult& res, const RunOptions& o,
                        bool trajectory) {
  const Scene& sc = run.scene();
  const FluidDerived& d = run.derived();
  const double n = static_cast<double>(d.n_fluid + d.n_wall + d.n_boundary);
  // the rate of the steps this process did (after a restart: those after the checkpoint)
  std::cout << fmt::format(
      "SPH {}: {} steps to t = {:.6g}; {} of them in {:.1f} s ({:.3g} particle-steps/s)\n",
      d.n_spheres > 0 ? "suspension" : "fluid", res.steps_done, run.time(), run.driven_steps(),
      res.wall_seconds,
      static_cast<double>(run.driven_steps()) * n / std::max(res.wall_seconds, 1e-9));
  std::cout << fmt::format("reference: {}\n", d.flow_name);
  if (d.flow != FluidFlow::kNone)
    std::cout << fmt::format("last profile: max |SPH - analytic| / U_ref = {:.3e}\n",
                             res.profile_error);
  if (d.flow == FluidFlow::kChannel)
    std::cout << fmt::format(
        "wall shear stress / analytic = {:.5f}; bulk shear rate (line fit, middle) = {:.6g}\n",
        res.wall_stress_ratio, res.bulk_shear_rate);
  if (d.flow == FluidFlow::kTaylorGreen)
    std::cout << fmt::format("energy decay rate / 4 nu k^2 = {:.5f}\n", res.decay_rate_ratio);
  std::cout << fmt::format(
      "max |rho/rho_ref - 1| = {:.3e} (that particle {:.3g} a from a sphere surface, {:.3g} a "
      "from a wall); 99th percentile {:.3e} (mean over samples)\n",
      res.density_dev_max, res.density_dev_sphere_dist, res.density_dev_wall_dist,
      res.density_dev_p99_mean);
  if (d.n_spheres > 0 && sc.walls.enabled)
    std::cout << fmt::format(
        "eta_r = {:.4f} +- {:.4f}  (SPH suspension: {} spheres, a/dx = {:.3g}; gdot_eff = {:.5g}, "
        "nominal {:.5g}; {} samples after strain {:g}; min gap {:.3e} a)\n",
        res.eta_r, res.eta_r_err, d.n_spheres, run.spheres().max_radius() / d.dx, res.gdot_eff,
        d.gdot, res.samples_averaged, sc.run.transient_strain, res.min_gap);
  if (d.n_spheres > 0) std::cout << warnings_text(res.warnings, sc.integrator);
  std::cout << "outputs: " << o.out_dir
            << "/summary.json, timeseries.csv, profiles.csv, profiles.svg, "
            << (d.flow == FluidFlow::kTaylorGreen ? "energy.svg" : "wall_stress.svg")
            << (d.n_spheres > 0 && d.gdot > 0.0
                    ? ", eta_r_vs_strain.svg, gap_samples.csv, gap_shear_rates.svg, "
                      "spheres_final.csv"
                    : "")
            << (trajectory ? ", trajectory.h5 (H5MD) + .xdmf (ParaView)" : "") << "\n";
}

// What `run` prints for lubrication dynamics.
void print_ld_result(const Simulation& sim, const RunResult& res, const RunOptions& o,
                     bool trajectory) {
  std::cout << fmt::format(
      "eta_r = {:.4f} +- {:.4f}  (gdot_eff = {:.5g}, nominal {:.5g}; gdot* = {:.4g}; phi = {:.4f}; "
      "N = {}; {} steps, {} of them in {:.1f} s; min gap {:.3e} a; momentum residual {:.1e})\n",
      res.eta_r, res.eta_r_err, res.gdot_eff, sim.derived().gdot, sim.derived().gdot_star,
      sim.derived().phi, sim.derived().n, res.steps_done, sim.driven_steps(), res.wall_seconds,
      res.min_gap, res.momentum_residual);
  std::cout << warnings_text(res.warnings, sim.scene().integrator);
  std::cout << "outputs: " << o.out_dir << "/summary.json, timeseries.csv, gap_samples.csv, "
            << (res.profile.z.empty() ? "" : "velocity_profile.csv, ")
            << (trajectory ? "trajectory.h5 (H5MD) + .xdmf (ParaView), " : "") << "*.svg\n";
}

// One path for every mode: build (or restart) the run, own the output folder, attach the
// trajectory and checkpoint observers, drive it with the signal handlers installed, write the
// outputs, and on an early stop the checkpoint to continue from.
int cmd_run(const RunOptions& o) {
  if (o.out_dir.empty())
    throw InputError("(command line)", "--out", "is empty: give the name of an output folder");
  std::unique_ptr<Run> run;
  if (!o.restart.empty()) {
    if (!o.scene.empty() || !o.sets.empty())
      throw InputError(o.restart, "--restart",
                       "a restart continues the checkpoint's own scene: give no SCENE or --set");
    run = restart_run(o.restart);
  } else {
    const Scene sc = load_scene(o.scene, o.sets);
    if (sc.fluid.enabled)
      run = std::make_unique<FluidRun>(sc);
    else
      run = std::make_unique<Simulation>(sc);
  }
  const Scene& sc = run->scene();
  auto* sim = dynamic_cast<Simulation*>(run.get());
  auto* fluid = dynamic_cast<FluidRun*>(run.get());
  const bool progress = sc.output.progress && !o.quiet;
  run->set_progress_tty(::isatty(STDERR_FILENO) != 0);
  const long done = run->loop_steps();
  if (!o.quiet) {
    std::cerr << run->describe();
    const std::string what =
        sim ? fmt::format("{} spheres", sim->derived().n)
            : fmt::format("{} fluid + {} wall particles{}", fluid->derived().n_fluid,
                          fluid->derived().n_wall,
                          fluid->derived().n_spheres > 0
                              ? fmt::format(", {} spheres of {} boundary particles",
                                            fluid->derived().n_spheres, fluid->derived().n_boundary)
                              : "");
    std::cerr << (done > 0 ? fmt::format("continuing from step {} of {} ({}) -> {}\n", done,
                                         run->planned_steps(), what, o.out_dir)
                           : fmt::format("running {} steps ({}) -> {}\n", run->planned_steps(),
                                         what, o.out_dir));
  }
  const OutputFolderLock lock(o.out_dir);  // this run owns the folder until it returns
  std::unique_ptr<TrajectoryWriter> traj;
  if (sc.output.trajectory_every > 0) traj = std::make_unique<TrajectoryWriter>(o.out_dir, *run);
  CheckpointWriter ckpt(o.out_dir, o.checkpoint_every);
  ObserverList observers;
  observers.add(traj.get());
  observers.add(&ckpt);
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  run->set_stop(&g_stop_signal, o.stop_after);
  std::ostream* out = progress ? &std::cerr : nullptr;
  bool interrupted = false;
  long steps_done = 0;
  // after the mode's run, what every mode does: default signal handling again, the checkpoint of a
  // stopped run, the outputs and the printed result
  auto finish = [&](auto& mode, const auto& res, auto&& write_outputs, auto&& print_result) {
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    if (res.interrupted) write_checkpoint(ckpt.path(), *run);
    write_outputs(o.out_dir, mode, res);
    print_result(mode, res, o, traj != nullptr);
    interrupted = res.interrupted;
    steps_done = res.steps_done;
  };
  if (sim)
    finish(*sim, sim->run(out, &observers), write_run_outputs, print_ld_result);
  else
    finish(*fluid, fluid->run(out, &observers), write_fluid_outputs, print_fluid_result);
  if (traj && traj->continued())
    std::cout << fmt::format("trajectory.h5 continued from step {} (frames after it dropped)\n",
                             done);
  if (interrupted) {
    std::cout << fmt::format(
        "stopped at step {} of {}{}; checkpoint {}; continue with: sphlub run --restart {} --out "
        "{}\n",
        steps_done, run->planned_steps(),
        g_stop_signal ? fmt::format(" by signal {}", static_cast<int>(g_stop_signal)) : "",
        ckpt.path(), ckpt.path(), o.out_dir);
    if (g_stop_signal) return 128 + static_cast<int>(g_stop_signal);
  }
  return 0;
}

int cmd_describe(const std::string& scene_path, const std::vector<std::string>& sets) {
  Scene sc = load_scene(scene_path, sets);
  if (sc.fluid.enabled) {
    std::cout << FluidRun(sc, FluidRun::Build::kDescribe).describe_text();
    return 0;
  }
  Simulation sim(sc);
  std::cout << describe_text(sim);
  return 0;
}

void write_text(const std::string& path, const std::string& option, const std::string& text) {
  std::ofstream out(path);
  if (!out) throw InputError(path, option, "cannot open the output file for writing");
  out << text;
  if (!out) throw InputError(path, option, "error while writing");
  std::cout << "wrote " << path << "\n";
}

int cmd_forces(const std::string& scene_path, const std::string& json, const std::string& csv,
               const std::vector<std::string>& sets) {
  Scene sc = load_scene(scene_path, sets);
  if (sc.fluid.enabled)
    throw InputError(sc.name, "fluid.enabled",
                     "`forces` reports forces on spheres; this fluid scene has none");
  Simulation sim(sc);
  std::cout << forces_text(sim);
  if (!json.empty()) write_text(json, "--json", forces_json(sim));
  if (!csv.empty()) write_text(csv, "--csv", forces_csv(sim));
  return 0;
}

// `sphlub plot RUN_DIR`: the embedded scripts/plot_run.py, run with Debian's Python (which has
// matplotlib from python3-matplotlib; a python3 earlier on PATH may be another build).
int cmd_plot(const std::string& run_dir, const std::string& out) {
  if (!std::filesystem::is_directory(run_dir))
    throw InputError(run_dir, "RUN_DIR", "not a folder (give the --out folder of a sphlub run)");
  const std::string python = "/usr/bin/python3";
  if (!std::filesystem::exists(python))
    throw InputError(python, "", "not found: install python3 and python3-matplotlib");
  // the script goes into a private folder made by mkdtemp (mode 0700, a name nobody can
  // predict), never to a fixed name in the shared temporary folder
  std::string tmpl = (std::filesystem::temp_directory_path() / "sphlub_plot_XXXXXX").string();
  if (::mkdtemp(tmpl.data()) == nullptr)
    throw InputError(tmpl, "", "cannot create a private temporary folder for the plotting script");
  const std::filesystem::path script = std::filesystem::path(tmpl) / "plot_run.py";
  {
    std::ofstream f(script, std::ios::out | std::ios::trunc);
    if (!f) {
      std::filesystem::remove_all(tmpl);
      throw InputError(script.string(), "", "cannot write the plotting script");
    }
    f << embedded_plot_script();
  }
  auto quote = [](const std::string& a) {
    std::string q = "'";
    for (char c : a) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
  };
  std::string cmd = python + " " + quote(script.string()) + " " + quote(run_dir);
  if (!out.empty()) cmd += " --out " + quote(out);
  const int rc = std::system(cmd.c_str());
  std::error_code ec;
  std::filesystem::remove_all(tmpl, ec);
  return rc == 0 ? 0 : 2;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sphlub: rheology of noncolloidal suspensions (lubrication dynamics, SPH fluid)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("sphlub ") + SPHLUB_VERSION);

  std::string scene, out_dir = "sphlub_out", json, csv;
  std::vector<std::string> sets;
  RunOptions ro;
  auto* run = app.add_subcommand("run", "run a scene (default: the embedded default scene)");
  run->add_option("scene", ro.scene, "scene TOML file or embedded scene name");
  run->add_option("--out", ro.out_dir, "output folder")->default_val("sphlub_out");
  run->add_option("--set", ro.sets, "override a scene key: section.key=value (repeatable)");
  run->add_flag("--quiet", ro.quiet, "no progress and no scene description on stderr");
  run->add_option("--checkpoint-every", ro.checkpoint_every,
                  "write OUT/checkpoint.h5 every this many steps (atomically replaced)")
      ->check(CLI::Range(0L, 1000000000000L));
  run->add_option("--stop-after", ro.stop_after,
                  "stop after this step with a checkpoint (continue later with --restart)")
      ->check(CLI::Range(0L, 1000000000000L));
  run->add_option("--restart", ro.restart, "continue the run of a checkpoint file");
  auto* desc = app.add_subcommand("describe", "print the resolved scene");
  desc->add_option("scene", scene, "scene TOML file or embedded scene name");
  desc->add_option("--set", sets, "override a scene key");

  auto* forces = app.add_subcommand("forces", "evaluate the effects on the initial state");
  forces->add_option("scene", scene, "scene TOML file or embedded scene name")->required();
  forces->add_option("--json", json, "write per-sphere forces and torques to this JSON file");
  forces->add_option("--csv", csv,
                     "write the total force and torque per sphere (id,fx,fy,fz,tx,ty,tz) as CSV");
  forces->add_option("--set", sets, "override a scene key");

  std::vector<std::string> cases;
  bool quick = false;
  auto* val = app.add_subcommand("validate", "run validation cases and print a table");
  val->add_option("cases", cases, "case names (default: all)");
  val->add_flag("--quick", quick, "quick variants (as in the test suite)");
  val->add_option("--json", json, "write the results as JSON");
  val->add_option("--out", out_dir, "folder for the case reports and plots");

  auto* scenes = app.add_subcommand("scenes", "list the embedded example scenes");
  std::string run_dir, plot_out;
  auto* plot = app.add_subcommand("plot", "PNG plots of a run folder (needs python3-matplotlib)");
  plot->add_option("run_dir", run_dir, "the --out folder of a sphlub run")->required();
  plot->add_option("--out", plot_out, "folder for the PNGs (default: the run folder)");

  // a first word that is neither an option nor a subcommand: say so (CLI11 would only say
  // that a subcommand is required)
  if (argc > 1 && argv[1][0] != '-') {
    const std::string word = argv[1];
    std::string names;
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
      names += (names.empty() ? "" : ", ") + sub->get_name();
      known = known || sub->get_name() == word;
    }
    if (!known) {
      std::cerr << "sphlub: error: unknown command '" << word << "'; allowed: " << names
                << " (sphlub --help)\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help / --version exit 0; every bad command line exits 2, like bad input files
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (*run) return cmd_run(ro);
    if (*desc) return cmd_describe(scene, sets);
    if (*forces) return cmd_forces(scene, json, csv, sets);
    if (*val) return run_validation_cli(cases, quick, json, val->count("--out") ? out_dir : "");
    if (*plot) return cmd_plot(run_dir, plot_out);
    if (*scenes) {
      for (const std::string& n : embedded_scene_names()) std::cout << n << "\n";
      return 0;
    }
  } catch (const InputError& e) {
    std::cerr << "sphlub: error: " << e.what() << "\n";
    return 2;
  } catch (const SimulationError& e) {
    std::cerr << "sphlub: simulation failed: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "sphlub: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
