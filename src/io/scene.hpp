// A scene: everything a run needs, read strictly from a TOML file (or an embedded scene).
//
//   [box]        length = [Lx, Ly, Lz] (a), periodic = [true, true, false]
//   [walls]      enabled, gdot_star (applied nominal shear rate 6 pi eta0 a^2 gdot / F0)
//   [spheres]    source = "packing" | "csv" | "lammps", phi | n, radius, min_gap, seed, density,
//                file, velocities
//   [solvent]    eta0, rheology, gdot_c_star, m, eta_inf_ratio
//   [[effects]]  type = "lubrication" | "repulsion", then that effect's parameters
//   [integrator] type = "splitting" | "explicit", dt, ...
//   [neighbor]   skin
//   [run]        strain | steps, transient_strain
//   [output]     every, gap_samples, bulk_margin, blocks, progress
// Only the effects listed are built. Every parameter has a default (its struct's initialiser),
// a dimension in reduced units (a, eta0, F0) and an allowed range.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "boundary/geometry.hpp"
#include "core/params.hpp"
#include "core/spheres.hpp"
#include "effects/effect.hpp"
#include "effects/rheology.hpp"
#include "integrators/integrator.hpp"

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
  template <class V>
  void visit(V& v) {
    v.choice("source", source, {"packing", "csv", "lammps"}, "where the spheres come from");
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

struct RunParams {
  double strain = 2.0;
  long steps = 0;
  double transient_strain = 0.5;
  template <class V>
  void visit(V& v) {
    v.number("strain", strain, "1", "run length as applied strain gdot t (walls)",
             Range::positive());
    v.integer("steps", steps, "1", "run length in steps (overrides strain when > 0)",
              Range{0, 1e12});
    v.number("transient_strain", transient_strain, "1", "strain discarded before averaging",
             Range::non_negative());
  }
};

struct OutputParams {
  long every = 20;
  long gap_samples = 20000;
  double bulk_margin = 0.2;
  long blocks = 8;
  bool progress = true;
  long trajectory_every = 500;
  double progress_interval = 10.0;
  template <class V>
  void visit(V& v) {
    v.integer("every", every, "1", "sample observables every this many steps", Range{1, 1e9});
    v.integer("trajectory_every", trajectory_every, "1",
              "write a sphere frame to trajectory.h5 (H5MD) every this many steps; 0 = no "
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

// Builds the spheres of a scene (packing or file), checks them, sets initial velocities.
Spheres build_spheres(const Scene& scene);

// Names of the embedded scenes, and their text ("" if unknown).
std::vector<std::string> embedded_scene_names();
std::string embedded_scene(const std::string& name);
extern const char* const kDefaultSceneName;

}  // namespace sphlub
