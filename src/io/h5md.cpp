#include "io/h5md.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>

#include "core/error.hpp"

namespace sphlub {

H5mdWriter::H5mdWriter(const std::string& path, const Box& box, const Spheres& s,
                       const std::string& scene_text, const std::string& describe_text)
    : path_(path), f_(path, h5::File::Mode::kTruncate), box_(box), n_(s.size()) {
  f_.make_group("/h5md");
  f_.write_attr("/h5md", "version", std::vector<std::int64_t>{1, 1});
  f_.write_attr("/h5md/author", "name", std::string("sphlub user"));
  f_.write_attr("/h5md/creator", "name", std::string("sphlub"));
  f_.write_attr("/h5md/creator", "version", std::string(SPHLUB_VERSION));

  const std::string b = "/particles/spheres/box";
  f_.make_group(b);
  f_.write_attr_int(b, "dimension", 3);
  std::vector<std::string> boundary;
  for (int k = 0; k < 3; ++k) boundary.push_back(box.periodic[k] ? "periodic" : "none");
  f_.write_attr(b, "boundary", boundary);

  f_.write("/particles/spheres/species", std::vector<std::int64_t>(n_, 0), {n_});
  f_.write("/particles/spheres/radius", s.radius, {n_});
  f_.write_attr("/particles/spheres/radius", "reduced_unit", std::string("a"));

  f_.write_string("/parameters/scene", scene_text);
  f_.write_string("/parameters/describe", describe_text);
  f_.write_attr("/parameters", "sphlub_version", std::string(SPHLUB_VERSION));
  f_.write_attr("/parameters", "units",
                std::string("reduced: length a (sphere radius), viscosity eta0 (solvent), force "
                            "F0 (repulsion); time eta0 a^2/F0"));
  f_.flush();
}

void H5mdWriter::series(const std::string& group, bool integer,
                        const std::vector<std::size_t>& dims, const std::string& unit) {
  if (!created_.insert(group).second) return;
  f_.create_series(group + "/step", true, {});
  f_.create_series(group + "/time", false, {});
  f_.write_attr(group + "/time", "reduced_unit", std::string("eta0 a^2/F0"));
  f_.create_series(group + "/value", integer, dims);
  if (!unit.empty()) f_.write_attr(group + "/value", "reduced_unit", unit);
}

void H5mdWriter::stamp(const std::string& group, long step, double time) {
  f_.append(group + "/step", std::vector<std::int64_t>{step});
  f_.append(group + "/time", std::vector<double>{time});
}

void H5mdWriter::write_spheres(long step, double time, const Spheres& s) {
  if (s.size() != n_)
    throw SimulationError(fmt::format("{}: sphere count changed ({} -> {})", path_, n_, s.size()));
  const std::string p = "/particles/spheres/";
  // edges as the D x D matrix of box vectors (H5MD allows a vector or a matrix; MDAnalysis
  // reads the matrix form)
  series(p + "box/edges", false, {3, 3}, "a");
  stamp(p + "box/edges", step, time);
  const Vec3& L = box_.length;
  f_.append(p + "box/edges/value",
            std::vector<double>{L.x(), 0.0, 0.0, 0.0, L.y(), 0.0, 0.0, 0.0, L.z()});
  auto vec3 = [&](const std::string& name, const std::vector<Vec3>& v, const std::string& unit) {
    series(p + name, false, {n_, 3}, unit);
    stamp(p + name, step, time);
    std::vector<double> flat;
    flat.reserve(3 * n_);
    for (const Vec3& x : v) flat.insert(flat.end(), {x.x(), x.y(), x.z()});
    f_.append(p + name + "/value", flat);
  };
  vec3("position", s.x, "a");
  vec3("velocity", s.v, "a F0/(eta0 a^2)");
  vec3("angular_velocity", s.omega, "F0/(eta0 a^2)");
  series(p + "orientation", false, {n_, 4}, "1");
  stamp(p + "orientation", step, time);
  std::vector<double> quat;
  quat.reserve(4 * n_);
  for (std::size_t i = 0; i < n_; ++i) {
    const std::array<double, 4> q =
        i < s.orientation.size() ? s.orientation[i] : std::array<double, 4>{1.0, 0.0, 0.0, 0.0};
    quat.insert(quat.end(), q.begin(), q.end());
  }
  f_.append(p + "orientation/value", quat);
  series(p + "image", true, {n_, 3}, "");
  stamp(p + "image", step, time);
  std::vector<std::int64_t> img;
  img.reserve(3 * n_);
  for (std::size_t i = 0; i < n_; ++i)
    for (int k = 0; k < 3; ++k) img.push_back(i < s.image.size() ? s.image[i][k] : 0);
  f_.append(p + "image/value", img);
  frame_times_.emplace_back(step, time);
}

void H5mdWriter::write_observable(const std::string& name, long step, double time,
                                  const std::vector<double>& value,
                                  const std::vector<std::size_t>& dims, const std::string& unit) {
  const std::string g = "/observables/" + name;
  series(g, false, dims, unit);
  stamp(g, step, time);
  f_.append(g + "/value", value);
}

void H5mdWriter::flush() {
  f_.flush();
}

void H5mdWriter::write_xdmf(const std::string& xdmf_path) const {
  // Polyvertex grids, one per frame, whose geometry and attributes are hyperslabs of the H5MD
  // datasets (no data is copied). The file name is relative, so the pair can be moved together.
  const std::string h5 = std::filesystem::path(path_).filename().string();
  const std::size_t nf = frame_times_.size();
  auto slab = [&](std::size_t frame, const std::string& dataset, int width, const char* type) {
    return fmt::format(
        "          <DataItem ItemType=\"HyperSlab\" Dimensions=\"{n} {w}\" Type=\"HyperSlab\">\n"
        "            <DataItem Dimensions=\"3 3\" Format=\"XML\">{k} 0 0 1 1 1 1 {n} {w}"
        "</DataItem>\n"
        "            <DataItem Dimensions=\"{f} {n} {w}\" NumberType=\"{t}\" Precision=\"8\" "
        "Format=\"HDF\">{h5}:{ds}</DataItem>\n"
        "          </DataItem>\n",
        fmt::arg("n", n_), fmt::arg("w", width), fmt::arg("k", frame), fmt::arg("f", nf),
        fmt::arg("t", type), fmt::arg("h5", h5), fmt::arg("ds", dataset));
  };
  std::string x =
      "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      "<Xdmf Version=\"2.0\">\n  <Domain>\n"
      "    <Grid Name=\"spheres\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t k = 0; k < nf; ++k) {
    x += fmt::format(
        "      <Grid Name=\"step_{}\" GridType=\"Uniform\">\n        <Time Value=\"{:.17g}\"/>\n"
        "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\"/>\n"
        "        <Geometry GeometryType=\"XYZ\">\n",
        frame_times_[k].first, frame_times_[k].second, n_);
    x += slab(k, "/particles/spheres/position/value", 3, "Float");
    x += "        </Geometry>\n";
    x += fmt::format(
        "        <Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\">\n"
        "          <DataItem Dimensions=\"{}\" NumberType=\"Float\" Precision=\"8\" "
        "Format=\"HDF\">{}:/particles/spheres/radius</DataItem>\n        </Attribute>\n",
        n_, h5);
    for (const char* name : {"velocity", "angular_velocity"}) {
      x += fmt::format("        <Attribute Name=\"{}\" AttributeType=\"Vector\" Center=\"Node\">\n",
                       name);
      x += slab(k, fmt::format("/particles/spheres/{}/value", name), 3, "Float");
      x += "        </Attribute>\n";
    }
    x += "      </Grid>\n";
  }
  x += "    </Grid>\n  </Domain>\n</Xdmf>\n";
  // written to a temporary and renamed, so a reader never sees half a file
  const std::string tmp = xdmf_path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw InputError(xdmf_path, "", "cannot write the XDMF file");
    out << x;
  }
  std::filesystem::rename(tmp, xdmf_path);
}

}  // namespace sphlub
