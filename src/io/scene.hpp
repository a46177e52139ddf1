// A scene: everything a run needs, read strictly from a TOML file (or an embedded scene).
//
//   [box]        length = [Lx, Ly, Lz] (a), periodic = [true, true, false]
//   [walls]      enabled, gdot_star (applied nominal shear rate 6 pi eta0 a^2 gdot / F0)
//   [spheres]    source = "packing" | "csv" | "lammps", phi | n, radius, min_gap, seed, density,
//                file, velocities
//   [solvent]    eta0, rheology, gdot_c_star, m, eta_inf_ratio
//   [fluid]      enabled, dx, rc_over_dx, kernel, density, mach, eos, viscous, body_force, ...
//                (the SPH solvent; physics.md 2)
//   [[effects]]  type = "lubrication" | "repulsion", then that effect's parameters
//   [integrator] type = "splitting" | "explicit", dt, ...
//   [neighbor]   skin
//   [run]        strain | steps, transient_strain
//   [output]     every, gap_samples, bulk_margin, blocks, progress
// Only the effects listed are built. Every parameter has a default (its struct's initialiser),
// a dimension in reduced units (a, eta0, F0) and an allowed range.
#pragma once
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "boundary/geometry.hpp"
#include "core/params.hpp"
#include "core/spheres.hpp"
#include "effects/effect.hpp"
#include "effects/rheology.hpp"
#include "integrators/integrator.hpp"
#include "sph/fluid_params.hpp"

namespace sphlub {

struct BoxParams {
  Vec3 length{12.0, 12.0, 12.0};
  std::array<bool, 3> periodic{true, true, true};
  template <class V>
  void visit(V& v) {
    v.vector3("length", length, "a", "box edge lengths", Range::positive());
    v.bool3("periodic", periodic, "periodic directions; z must be bounded iff there are walls");
  }
};

struct WallParams {
  bool enabled = false;
  double gdot_star = 10.0;
  template <class V>
  void visit(V& v) {
    v.boolean("enabled", enabled, "plane walls at z = 0 and z = L_z moving at -V_w, +V_w along x");
    v.number("gdot_star", gdot_star, "1",
             "applied shear rate 2 V_w / L_z as gdot* = 6 pi eta0 a^2 gdot / F0",
             Range::non_negative());
  }
};

struct SphereParams {
  std::string source = "packing";
  double phi = 0.4;
  long n = 0;
  double radius = 1.0;
  double min_gap = 2e-3;
  long seed = 1;
  double density = 0.02;
  double stokes = 0.01;
  std::string file;
  std::string velocities = "affine";
  double velocity_scale = 0.0;
  std::string motion = "free";
  template <class V>
  void visit(V& v) {
    v.choice("source", source, {"packing", "csv", "lammps", "none"},
             "where the spheres come from (none: a fluid without spheres)");
    v.number("phi", phi, "1", "packing: target volume fraction (used when n = 0)",
             Range{0.0, 0.55, true, false});
    v.integer("n", n, "1", "packing: number of spheres (0 = from phi)", Range{0, 1e8});
    v.number("radius", radius, "a", "packing: sphere radius", Range::positive());
    v.number("min_gap", min_gap, "a", "packing: smallest surface gap (pairs and walls)",
             Range::non_negative());
    v.integer("seed", seed, "1", "packing: random seed", Range{0, 9.0e15});
    v.number("stokes", stokes, "1",
             "Stokes number St = density a^2 gdot / eta0 fixing the density under shear (0: use "
             "density)",
             Range::non_negative());
    v.number("density", density, "eta0^2/F0", "sphere mass density when stokes = 0 or no shear",
             Range::positive());
    v.text("file", file, "csv / lammps: path, relative to the scene file");
    v.choice("velocities", velocities, {"affine", "zero", "random", "file"},
             "initial velocities: affine shear profile, zero, random, or from the file");
    v.number("velocity_scale", velocity_scale, "a F0/(eta0 a^2)",
             "random: standard deviation of each velocity component", Range::non_negative());
    v.choice("motion", motion, {"free", "prescribed"},
             "SPH fluid: free rigid bodies, or spheres kept at their initial velocities and "
             "angular velocities (e.g. held fixed: velocities = \"zero\")");
  }
};

struct NeighborParams {
  double skin = 0.2;
  template <class V>
  void visit(V& v) {
    v.number("skin", skin, "a", "Verlet skin; the list is rebuilt past skin/2 displacement",
             Range::non_negative());
  }
};

// The SPH solvent (physics.md 2.1-2.4, 2.6). Time unit t0 = eta0 a^2/F0, velocity a/t0, mass
// density eta0^2/(F0 a^2) (so that eta0 / density is a kinematic viscosity in a^2/t0). Fluid
// particles fill the box on a simple cubic lattice of spacing dx (each box length a whole number
// of dx); with walls, ceil(r_c/dx) layers of wall particles lie beyond z = 0 and z = L_z.
struct FluidSceneParams {
  bool enabled = false;
  double dx = 0.25;
  double rc_over_dx = 4.0;
  std::string kernel = "quintic";
  double density = 1.0;
  double reynolds = 0.0;
  double mach = 0.1;
  double sound_speed = 0.0;
  std::string eos = "linear";
  double tait_gamma = 7.0;
  double background_pressure = 0.01;
  std::string initial = "rest";
  double initial_speed = 1.0;
  double sphere_shell = 0.0;
  double sphere_fluid_gap = 0.0;
  SphModelParams model;  // the keys the solver takes as given (sph/fluid_params.hpp)
  template <class V>
  void visit(V& v) {
    v.boolean("enabled", enabled, "SPH solvent: fluid particles on a lattice, walls as particles");
    v.number("dx", dx, "a", "lattice spacing of the fluid particles", Range::positive());
    v.number("rc_over_dx", rc_over_dx, "1", "kernel support r_c over dx (quintic: h = r_c/3)",
             Range{1.0, 10.0, false, false});
    v.choice("kernel", kernel, {"quintic", "wendland_c2"},
             "quintic spline (support 3h) or Wendland C2 (support 2h)");
    v.number("density", density, "eta0^2/(F0 a^2)", "fluid mass density rho", Range::positive());
    v.number("reynolds", reynolds, "1",
             "particle Reynolds number Re_p = rho gdot a^2 / eta0 with the nominal gdot = 2 V_w / "
             "L_z: when > 0 it sets rho (and the spheres' mass) and density is ignored, so a rate "
             "sweep keeps Re_p fixed",
             Range::non_negative());
    v.number("mach", mach, "1",
             "sound speed c = U_ref / mach (U_ref: wall speed, initial speed or the Poiseuille "
             "centre-line speed, the largest); ignored when sound_speed > 0",
             Range{0.0, 1.0, true, false});
    v.number("sound_speed", sound_speed, "a/t0", "sound speed c (0: from mach)",
             Range::non_negative());
    v.choice(
        "eos", eos, {"linear", "tait"},
        "p = c^2 (rho - rho_ref) + p_b, or Tait (rho c^2/gamma)[(rho/rho_ref)^gamma - 1] + p_b");
    v.number("tait_gamma", tait_gamma, "1", "Tait exponent", Range{1.0, 20.0, false, false});
    v.number("background_pressure", background_pressure, "1",
             "background pressure p_b in units of rho U_ref^2", Range::non_negative());
    model.visit(v);
    v.choice("initial", initial, {"rest", "affine", "taylor_green", "uniform"},
             "initial velocity: rest, the walls' linear shear profile, U (sin kx cos ky, "
             "-cos kx sin ky, 0) with k = 2 pi/L_x, or a uniform U along x (fluid particles)");
    v.number("initial_speed", initial_speed, "a/t0", "taylor_green / uniform: the speed U",
             Range::positive());
    v.number("sphere_shell", sphere_shell, "a",
             "spheres: depth of the shell of boundary particles below the surface (0: r_c)",
             Range::non_negative());
    v.number("sphere_fluid_gap", sphere_fluid_gap, "a",
             "spheres: fluid lattice points closer than this to a surface are removed at start",
             Range::non_negative());
  }
};

struct RunParams {
  double strain = 2.0;
  long steps = 0;
  double time = 0.0;
  double transient_strain = 0.5;
  template <class V>
  void visit(V& v) {
    v.number("strain", strain, "1", "run length as applied strain gdot t (walls)",
             Range::positive());
    v.integer("steps", steps, "1", "run length in steps (overrides strain and time when > 0)",
              Range{0, 1e12});
    v.number("time", time, "eta0 a^2/F0", "run length in time (overrides strain when > 0)",
             Range::non_negative());
    v.number("transient_strain", transient_strain, "1", "strain discarded before averaging",
             Range::non_negative());
  }
};

struct OutputParams {
  long every = 20;
  long profiles = 5;
  long gap_samples = 20000;
  double bulk_margin = 0.2;
  long blocks = 8;
  bool progress = true;
  long trajectory_every = 500;
  double progress_interval = 10.0;
  template <class V>
  void visit(V& v) {
    v.integer("every", every, "1", "sample observables every this many steps", Range{1, 1e9});
    v.integer("profiles", profiles, "1",
              "fluid: velocity-profile snapshots against the analytic solution, evenly spaced in "
              "time (the last at the end)",
              Range{1, 1000});
    v.integer("trajectory_every", trajectory_every, "1",
              "write a frame (spheres, or fluid particles) to trajectory.h5 (H5MD) every this many "
              "steps; 0 = no "
              "trajectory",
              Range{0, 1e9});
    v.integer("gap_samples", gap_samples, "1", "most (s, |n.v|, gdot_loc) pair samples kept",
              Range{0, 1e9});
    v.number("bulk_margin", bulk_margin, "1",
             "fraction of L_z next to each wall left out of the velocity-profile fit",
             Range{0.0, 0.45, false, false});
    v.integer("blocks", blocks, "1", "blocks for the standard error of eta_r", Range{2, 1000});
    v.boolean("progress", progress, "print progress (rate, ETA) to stderr");
    v.number("progress_interval", progress_interval, "s",
             "seconds between progress lines when stderr is not a terminal",
             Range{0.0, 1e6, true, false});
  }
};

struct Scene {
  std::string name;       // file path or embedded scene name
  std::string directory;  // for relative paths in the scene
  std::string title;
  BoxParams box;
  WallParams walls;
  SphereParams spheres;
  SolventParams solvent;
  FluidSceneParams fluid;
  std::vector<std::shared_ptr<Effect>> effects;
  IntegratorParams integrator;
  NeighborParams neighbor;
  RunParams run;
  OutputParams output;
  std::string source_text;  // the TOML as read, after --set overrides

  Geometry geometry() const;
};

// Parses a scene from text. `name` labels errors (file path, embedded name). `overrides` are
// "key=value" strings (e.g. "walls.gdot_star=100", "lubrication.model=squeeze"); an effect is
// addressed by its type or by "effects.<index>".
Scene parse_scene(const std::string& text, const std::string& name, const std::string& directory,
                  const std::vector<std::string>& overrides = {});
// Loads `spec`: an existing file, else an embedded scene name; empty means the default scene.
Scene load_scene(const std::string& spec, const std::vector<std::string>& overrides = {});

// Names of the embedded scenes, and their text ("" if unknown).
std::vector<std::string> embedded_scene_names();
std::string embedded_scene(const std::string& name);
extern const char* const kDefaultSceneName;

}  // namespace sphlub
