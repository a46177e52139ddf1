// Trajectory files in H5MD 1.1 (de Buyl, Colberg & Hoefling, Comput. Phys. Commun. 185, 1546
// (2014); https://www.nongnu.org/h5md/h5md.html) with an XDMF sidecar for ParaView.
//
//   /h5md                      version = [1, 1]; author (name); creator (name = sphlub, version)
//   /particles/spheres/box     dimension = 3, boundary = periodic|none per axis;
//                              edges/{step,time,value [F x 3 x 3]} (box vectors as rows; a time
//                              series in matrix form, as MDAnalysis reads box/edges/value)
//   /particles/spheres/{position, velocity, angular_velocity, image}/{step [F], time [F],
//                              value [F x N x 3]}   (image: int64, periodic directions counted)
//   /particles/spheres/orientation/{step, time, value [F x N x 4]}  unit quaternion (w, x, y, z)
//   /particles/spheres/species [N] (0), radius [N]           (time independent)
//   /observables/NAME/{step, time, value [F x ...]}          (scalars, vectors, 3x3 tensors)
//   /parameters/scene (the resolved scene TOML), /parameters/describe (sphlub describe),
//                              attribute sphlub_version
// Every value (and time) dataset carries a `reduced_unit` attribute (units a, eta0, F0). H5MD's
// own `unit` attribute is for physical units, and readers such as MDAnalysis reject a `unit` they
// cannot translate (even with convert_units=False), so reduced units get their own name.
// The writer flushes on request, so a killed run leaves every frame up to the last flush.
#pragma once
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "core/box.hpp"
#include "core/spheres.hpp"
#include "io/hdf5_file.hpp"

namespace sphlub {

class H5mdWriter {
 public:
  // Creates (truncates) `path`, writes the fixed groups. `walls` marks z as bounded.
  H5mdWriter(const std::string& path, const Box& box, const Spheres& s,
             const std::string& scene_text, const std::string& describe_text);

  // One frame of the spheres (positions wrapped into the box, image counters alongside).
  void write_spheres(long step, double time, const Spheres& s);
  // One value of observable `name` (flattened row-major with shape dims; {} = scalar).
  void write_observable(const std::string& name, long step, double time,
                        const std::vector<double>& value, const std::vector<std::size_t>& dims,
                        const std::string& unit);
  void flush();

  long frames() const { return static_cast<long>(frame_times_.size()); }
  // Writes the XDMF sidecar describing the frames written so far (rewritten each call).
  void write_xdmf(const std::string& xdmf_path) const;
  const std::string& path() const { return path_; }

 private:
  void series(const std::string& group, bool integer, const std::vector<std::size_t>& dims,
              const std::string& unit);
  void stamp(const std::string& group, long step, double time);

  std::string path_;
  h5::File f_;
  Box box_;
  std::size_t n_;
  std::set<std::string> created_;
  std::vector<std::pair<long, double>> frame_times_;
};

}  // namespace sphlub
