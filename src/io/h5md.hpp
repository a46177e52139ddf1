// Trajectory files in H5MD 1.1 (de Buyl, Colberg & Hoefling, Comput. Phys. Commun. 185, 1546
// (2014); https://www.nongnu.org/h5md/h5md.html) with an XDMF sidecar for ParaView.
//
//   /h5md                      version = [1, 1]; author (name); creator (name = sphlub, version)
//   /particles/GROUP/box       dimension = 3, boundary = periodic|none per axis;
//                              edges/{step,time,value [F x 3 x 3]} (box vectors as rows; a time
//                              series in matrix form, as MDAnalysis reads box/edges/value)
//   /observables/NAME/{step, time, value [F x ...]}          (scalars, vectors, 3x3 tensors)
//   /parameters/scene (the resolved scene TOML), /parameters/describe (sphlub describe),
//                              attribute sphlub_version
//
// Particle groups (one file may hold both: an SPH suspension writes spheres and fluid):
//   /particles/spheres/{position, velocity, angular_velocity, image}/{step [F], time [F],
//                              value [F x N x 3]}   (image: int64, periodic directions counted)
//   /particles/spheres/orientation/{step, time, value [F x N x 4]}  unit quaternion (w, x, y, z)
//   /particles/spheres/species [N] (0), radius [N]           (time independent)
//   /particles/fluid/{position, velocity}/{step, time, value [F x N x 3]}  every SPH particle
//                              (fluid, wall and sphere boundary particles, the solver's order)
//   /particles/fluid/{density, pressure}/{step, time, value [F x N]}  mass density m d and
//                              pressure at the last force evaluation
//   /particles/fluid/species [N]   0 fluid, 1 bottom wall, 2 top wall, 3 sphere boundary
//                              particle (time independent; attribute sphlub_species says so)
//   Wall and boundary particles carry the density and pressure the solver holds for them
//   (FluidState): the outer wall layers have part of their kernel support empty, so they read
//   below rho_ref. The box is the scene's box. With walls its z boundary is `none`: the walls
//   are the planes z = 0 and z = L_z and their particle layers lie outside the box.
//
// Every value (and time) dataset carries a `reduced_unit` attribute (units a, eta0, F0). H5MD's
// own `unit` attribute is for physical units, and readers such as MDAnalysis reject a `unit` they
// cannot translate (even with convert_units=False), so reduced units get their own name.
// The writer flushes on request, so a killed run leaves every frame up to the last flush.
// A restarted run reopens the file (H5mdTrajectory::reopen) and continues it: every time series
// is cut back to its entries at steps <= the checkpoint's step, so the frames written after the
// checkpoint by the run that was stopped appear once, and the steps keep increasing.
#pragma once
#include <cstdint>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/box.hpp"
#include "core/spheres.hpp"
#include "io/hdf5_file.hpp"

namespace sphlub {

class H5mdTrajectory {
 public:
  // Species codes of /particles/fluid/species.
  static constexpr std::int64_t kFluid = 0, kBottomWall = 1, kTopWall = 2, kSphereBoundary = 3;

  // Creates (truncates) `path` with a spheres group (if `spheres` is not null) and a fluid group
  // of the particles of `fluid_species` (if not empty). box.periodic[2] false marks z bounded.
  H5mdTrajectory(const std::string& path, const Box& box, const Spheres* spheres,
                 const std::vector<std::int64_t>& fluid_species, const std::string& scene_text,
                 const std::string& describe_text);
  // Reopens the trajectory `path` of a run that continues from step `after_step`: drops what
  // was written after that step, checks the groups against the particle counts (-1: group
  // absent) and continues appending.
  static std::unique_ptr<H5mdTrajectory> reopen(const std::string& path, const Box& box,
                                                long after_step, long n_spheres, long n_fluid);
  H5mdTrajectory(const H5mdTrajectory&) = delete;
  H5mdTrajectory& operator=(const H5mdTrajectory&) = delete;

  // One frame of the spheres (positions wrapped into the box, image counters alongside).
  void write_spheres(long step, double time, const Spheres& s);
  // One frame of the fluid: positions (scene coordinates), velocities, mass densities, pressures.
  void write_fluid(long step, double time, const std::vector<Vec3>& x, const std::vector<Vec3>& v,
                   const std::vector<double>& density, const std::vector<double>& pressure);
  // One value of observable `name` (flattened row-major with shape dims; {} = scalar).
  void write_observable(const std::string& name, long step, double time,
                        const std::vector<double>& value, const std::vector<std::size_t>& dims,
                        const std::string& unit);
  void flush();
  // Writes the XDMF sidecar for the frames so far (rewritten on each call): per frame one
  // Polyvertex grid per particle group (a spatial collection of both when there are two).
  void write_xdmf(const std::string& xdmf_path) const;
  const std::string& path() const { return path_; }

 private:
  struct Group {
    std::string name;
    std::size_t n = 0;
    std::vector<std::pair<long, double>> frame_times;
  };
  H5mdTrajectory(const std::string& path, h5::File::Mode mode);
  void add_group(const std::string& name, std::size_t n);
  Group& group(const std::string& name);
  std::string element(const Group& g, const std::string& name) const;
  void begin_frame(Group& g, long step, double time, std::size_t n);
  void append_vectors(const Group& g, const std::string& name, long step, double time,
                      const std::vector<Vec3>& v, const std::string& unit);
  void append_scalars(const Group& g, const std::string& name, long step, double time,
                      const std::vector<double>& v, const std::string& unit);
  void series(const std::string& group, bool integer, const std::vector<std::size_t>& dims,
              const std::string& unit);
  void stamp(const std::string& group, long step, double time);
  // Cuts the time series `group` (step, time, value) back to its entries at steps <= step.
  void cut_series(const std::string& group, long step);
  std::string xdmf_grid(const Group& g, std::size_t frame, const std::string& indent) const;

  std::string path_;
  h5::File f_;
  Box box_;
  std::vector<Group> groups_;
  std::set<std::string> created_;
};

}  // namespace sphlub
