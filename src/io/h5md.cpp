#include "io/h5md.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>

#include "core/error.hpp"

namespace sphlub {

namespace {
const char* const kTimeUnit = "eta0 a^2/F0";
const char* const kVelocityUnit = "a F0/(eta0 a^2)";  // a/t0
}  // namespace

H5mdTrajectory::H5mdTrajectory(const std::string& path, h5::File::Mode mode)
    : path_(path), f_(path, mode) {}

H5mdTrajectory::H5mdTrajectory(const std::string& path, const Box& box, const Spheres* spheres,
                               const std::vector<std::int64_t>& fluid_species,
                               const std::string& scene_text, const std::string& describe_text)
    : H5mdTrajectory(path, h5::File::Mode::kTruncate) {
  box_ = box;
  f_.make_group("/h5md");
  f_.write_attr("/h5md", "version", std::vector<std::int64_t>{1, 1});
  f_.write_attr("/h5md/author", "name", std::string("sphlub user"));
  f_.write_attr("/h5md/creator", "name", std::string("sphlub"));
  f_.write_attr("/h5md/creator", "version", std::string(SPHLUB_VERSION));
  f_.write_string("/parameters/scene", scene_text);
  f_.write_string("/parameters/describe", describe_text);
  f_.write_attr("/parameters", "sphlub_version", std::string(SPHLUB_VERSION));
  f_.write_attr("/parameters", "units",
                std::string("reduced: length a (sphere radius), viscosity eta0 (solvent), force "
                            "F0 (repulsion); time eta0 a^2/F0"));
  // the spheres first, in creation order: MDAnalysis's H5MD reader takes the first group h5py
  // lists, so it reads the spheres of an SPH suspension, not its fluid
  f_.make_group("/particles", true);
  if (spheres) {
    add_group("spheres", spheres->size());
    const Group& g = groups_.back();
    f_.write(element(g, "species"), std::vector<std::int64_t>(g.n, 0), {g.n});
    f_.write(element(g, "radius"), spheres->radius, {g.n});
    f_.write_attr(element(g, "radius"), "reduced_unit", std::string("a"));
  }
  if (!fluid_species.empty()) {
    add_group("fluid", fluid_species.size());
    const Group& g = groups_.back();
    f_.write(element(g, "species"), fluid_species, {g.n});
    f_.write_attr(element(g, "species"), "sphlub_species",
                  std::string("0 fluid, 1 bottom wall, 2 top wall, 3 sphere boundary particle"));
    if (!box.periodic[2])
      f_.write_attr(element(g, "box"), "sphlub_walls",
                    std::string("walls at z = 0 and z = L_z; their particles (species 1, 2) lie "
                                "outside the box, at z < 0 and z > L_z"));
  }
  f_.flush();
}

std::unique_ptr<H5mdTrajectory> H5mdTrajectory::reopen(const std::string& path, const Box& box,
                                                       long after_step, long n_spheres,
                                                       long n_fluid) {
  std::unique_ptr<H5mdTrajectory> t(new H5mdTrajectory(path, h5::File::Mode::kReadWrite));
  t->box_ = box;
  h5::File& f = t->f_;
  if (!f.exists("/h5md") || !f.exists("/particles"))
    throw InputError(path, "/h5md", "not an H5MD trajectory of sphlub: cannot continue it");
  for (const auto& [name, n] : {std::pair<std::string, long>{"spheres", n_spheres},
                                std::pair<std::string, long>{"fluid", n_fluid}}) {
    const bool has = f.exists("/particles/" + name);
    if (has != (n >= 0))
      throw InputError(path, "/particles/" + name,
                       fmt::format("the trajectory {} this group but the restarted run {}: it "
                                   "belongs to another run",
                                   has ? "has" : "lacks", n >= 0 ? "has it" : "does not"));
    if (!has) continue;
    std::vector<std::size_t> dims;
    f.read_int("/particles/" + name + "/species", &dims);
    if (dims.empty() || static_cast<long>(dims[0]) != n)
      throw InputError(path, "/particles/" + name + "/species",
                       fmt::format("{} particles, the restarted run has {}: the trajectory "
                                   "belongs to another run",
                                   dims.empty() ? 0 : dims[0], n));
    t->add_group(name, static_cast<std::size_t>(n));
  }
  // every time series: the particle elements, the box edges and the observables
  std::vector<std::string> series;
  for (const Group& g : t->groups_) {
    const std::string base = "/particles/" + g.name;
    for (const std::string& m : f.members(base))
      if (f.exists(base + "/" + m + "/step")) series.push_back(base + "/" + m);
    if (f.exists(base + "/box/edges/step")) series.push_back(base + "/box/edges");
  }
  if (f.exists("/observables"))
    for (const std::string& m : f.members("/observables"))
      if (f.exists("/observables/" + m + "/step")) series.push_back("/observables/" + m);
  for (const std::string& s : series) {
    t->cut_series(s, after_step);
    t->created_.insert(s);
  }
  for (Group& g : t->groups_) {
    const std::string pos = t->element(g, "position");
    if (!f.exists(pos + "/step")) continue;
    const std::vector<std::int64_t> step = f.read_int(pos + "/step");
    const std::vector<double> time = f.read_double(pos + "/time");
    for (std::size_t k = 0; k < step.size() && k < time.size(); ++k)
      g.frame_times.emplace_back(static_cast<long>(step[k]), time[k]);
  }
  f.flush();
  return t;
}

void H5mdTrajectory::cut_series(const std::string& group, long step) {
  const std::vector<std::int64_t> steps = f_.read_int(group + "/step");
  std::size_t keep = 0;
  while (keep < steps.size() && steps[keep] <= step) ++keep;
  for (const char* d : {"/step", "/time", "/value"}) f_.truncate(group + d, keep);
}

void H5mdTrajectory::add_group(const std::string& name, std::size_t n) {
  groups_.push_back(Group{name, n, {}});
  const std::string b = element(groups_.back(), "box");
  if (f_.exists(b)) return;
  f_.make_group(b);
  f_.write_attr_int(b, "dimension", 3);
  std::vector<std::string> boundary;
  for (int k = 0; k < 3; ++k) boundary.push_back(box_.periodic[k] ? "periodic" : "none");
  f_.write_attr(b, "boundary", boundary);
}

H5mdTrajectory::Group& H5mdTrajectory::group(const std::string& name) {
  for (Group& g : groups_)
    if (g.name == name) return g;
  throw SimulationError(fmt::format("{}: no particle group {}", path_, name));
}

std::string H5mdTrajectory::element(const Group& g, const std::string& name) const {
  return "/particles/" + g.name + "/" + name;
}

void H5mdTrajectory::series(const std::string& group, bool integer,
                            const std::vector<std::size_t>& dims, const std::string& unit) {
  if (!created_.insert(group).second) return;
  f_.create_series(group + "/step", true, {});
  f_.create_series(group + "/time", false, {});
  f_.write_attr(group + "/time", "reduced_unit", std::string(kTimeUnit));
  f_.create_series(group + "/value", integer, dims);
  if (!unit.empty()) f_.write_attr(group + "/value", "reduced_unit", unit);
}

void H5mdTrajectory::stamp(const std::string& group, long step, double time) {
  f_.append(group + "/step", std::vector<std::int64_t>{step});
  f_.append(group + "/time", std::vector<double>{time});
}

void H5mdTrajectory::begin_frame(Group& g, long step, double time, std::size_t n) {
  if (n != g.n)
    throw SimulationError(
        fmt::format("{}: {} particle count changed ({} -> {})", path_, g.name, g.n, n));
  // edges as the D x D matrix of box vectors (H5MD allows a vector or a matrix; MDAnalysis
  // reads the matrix form)
  const std::string e = element(g, "box/edges");
  series(e, false, {3, 3}, "a");
  stamp(e, step, time);
  const Vec3& L = box_.length;
  f_.append(e + "/value", std::vector<double>{L.x(), 0.0, 0.0, 0.0, L.y(), 0.0, 0.0, 0.0, L.z()});
  g.frame_times.emplace_back(step, time);
}

void H5mdTrajectory::append_vectors(const Group& g, const std::string& name, long step, double time,
                                    const std::vector<Vec3>& v, const std::string& unit) {
  const std::string e = element(g, name);
  series(e, false, {g.n, 3}, unit);
  stamp(e, step, time);
  std::vector<double> flat;
  flat.reserve(3 * g.n);
  for (std::size_t i = 0; i < g.n; ++i) {
    const Vec3 x = i < v.size() ? v[i] : Vec3::Zero();
    flat.insert(flat.end(), {x.x(), x.y(), x.z()});
  }
  f_.append(e + "/value", flat);
}

void H5mdTrajectory::append_scalars(const Group& g, const std::string& name, long step, double time,
                                    const std::vector<double>& v, const std::string& unit) {
  const std::string e = element(g, name);
  if (v.size() != g.n)
    throw SimulationError(
        fmt::format("{}: {} has {} values for {} particles", path_, e, v.size(), g.n));
  series(e, false, {g.n}, unit);
  stamp(e, step, time);
  f_.append(e + "/value", v);
}

void H5mdTrajectory::write_observable(const std::string& name, long step, double time,
                                      const std::vector<double>& value,
                                      const std::vector<std::size_t>& dims,
                                      const std::string& unit) {
  const std::string g = "/observables/" + name;
  series(g, false, dims, unit);
  stamp(g, step, time);
  f_.append(g + "/value", value);
}

void H5mdTrajectory::flush() {
  f_.flush();
}

void H5mdTrajectory::write_spheres(long step, double time, const Spheres& s) {
  Group& g = group("spheres");
  begin_frame(g, step, time, s.size());
  append_vectors(g, "position", step, time, s.x, "a");
  append_vectors(g, "velocity", step, time, s.v, kVelocityUnit);
  append_vectors(g, "angular_velocity", step, time, s.omega, "F0/(eta0 a^2)");
  const std::size_t n = g.n;
  series(element(g, "orientation"), false, {n, 4}, "1");
  stamp(element(g, "orientation"), step, time);
  std::vector<double> quat;
  quat.reserve(4 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::array<double, 4> q =
        i < s.orientation.size() ? s.orientation[i] : std::array<double, 4>{1.0, 0.0, 0.0, 0.0};
    quat.insert(quat.end(), q.begin(), q.end());
  }
  f_.append(element(g, "orientation/value"), quat);
  series(element(g, "image"), true, {n, 3}, "");
  stamp(element(g, "image"), step, time);
  std::vector<std::int64_t> img;
  img.reserve(3 * n);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) img.push_back(i < s.image.size() ? s.image[i][k] : 0);
  f_.append(element(g, "image/value"), img);
}

void H5mdTrajectory::write_fluid(long step, double time, const std::vector<Vec3>& x,
                                 const std::vector<Vec3>& v, const std::vector<double>& density,
                                 const std::vector<double>& pressure) {
  Group& g = group("fluid");
  begin_frame(g, step, time, x.size());
  append_vectors(g, "position", step, time, x, "a");
  append_vectors(g, "velocity", step, time, v, kVelocityUnit);
  append_scalars(g, "density", step, time, density, "eta0^2/(F0 a^2)");
  append_scalars(g, "pressure", step, time, pressure, "F0/a^2");
}

std::string H5mdTrajectory::xdmf_grid(const Group& g, std::size_t k, const std::string& in) const {
  // geometry and attributes are hyperslabs of the H5MD datasets (no data is copied); the file
  // name is relative, so the pair can be moved together
  const std::string h5 = std::filesystem::path(path_).filename().string();
  const std::size_t nf = g.frame_times.size(), n = g.n;
  // frame k of dataset [F x N x w] (w > 1) or [F x N] (w = 1): start, stride, count per axis
  auto slab = [&](const std::string& dataset, int width) {
    const bool vec = width > 1;
    const std::string dims = vec ? fmt::format("{} {}", n, width) : fmt::format("{}", n);
    const std::string sel =
        vec ? fmt::format("{} 0 0 1 1 1 1 {} {}", k, n, width) : fmt::format("{} 0 1 1 1 {}", k, n);
    return fmt::format(
        "{i}    <DataItem ItemType=\"HyperSlab\" Dimensions=\"{d}\" Type=\"HyperSlab\">\n"
        "{i}      <DataItem Dimensions=\"{r} {a}\" Format=\"XML\">{s}</DataItem>\n"
        "{i}      <DataItem Dimensions=\"{f} {d}\" NumberType=\"Float\" Precision=\"8\" "
        "Format=\"HDF\">{h5}:{ds}</DataItem>\n"
        "{i}    </DataItem>\n",
        fmt::arg("i", in), fmt::arg("d", dims), fmt::arg("r", 3), fmt::arg("a", vec ? 3 : 2),
        fmt::arg("s", sel), fmt::arg("f", nf), fmt::arg("h5", h5), fmt::arg("ds", dataset));
  };
  struct Array {
    const char* name;
    int width;
    bool constant, integer;
  };
  const std::vector<Array> arrays = g.name == "spheres"
                                        ? std::vector<Array>{{"radius", 1, true, false},
                                                             {"velocity", 3, false, false},
                                                             {"angular_velocity", 3, false, false}}
                                        : std::vector<Array>{{"velocity", 3, false, false},
                                                             {"density", 1, false, false},
                                                             {"pressure", 1, false, false},
                                                             {"species", 1, true, true}};
  std::string x = fmt::format(
      "{i}<Grid Name=\"{g}_step_{s}\" GridType=\"Uniform\">\n{i}  <Time Value=\"{t:.17g}\"/>\n"
      "{i}  <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{n}\"/>\n"
      "{i}  <Geometry GeometryType=\"XYZ\">\n",
      fmt::arg("i", in), fmt::arg("g", g.name), fmt::arg("s", g.frame_times[k].first),
      fmt::arg("t", g.frame_times[k].second), fmt::arg("n", n));
  x += slab(element(g, "position/value"), 3);
  x += in + "  </Geometry>\n";
  for (const Array& a : arrays) {
    x += fmt::format("{}  <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"Node\">\n", in,
                     a.name, a.width > 1 ? "Vector" : "Scalar");
    if (a.constant)
      x += fmt::format(
          "{}    <DataItem Dimensions=\"{}\" NumberType=\"{}\" Precision=\"8\" "
          "Format=\"HDF\">{}:{}</DataItem>\n",
          in, n, a.integer ? "Int" : "Float", h5, element(g, a.name));
    else
      x += slab(element(g, std::string(a.name) + "/value"), a.width);
    x += in + "  </Attribute>\n";
  }
  x += in + "</Grid>\n";
  return x;
}

void H5mdTrajectory::write_xdmf(const std::string& xdmf_path) const {
  std::string x =
      "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      "<Xdmf Version=\"2.0\">\n  <Domain>\n";
  x += fmt::format("    <Grid Name=\"{}\" GridType=\"Collection\" CollectionType=\"Temporal\">\n",
                   groups_.size() == 1 ? groups_[0].name : std::string("suspension"));
  const std::size_t nf = groups_.empty() ? 0 : groups_[0].frame_times.size();
  for (std::size_t k = 0; k < nf; ++k) {
    if (groups_.size() == 1) {
      x += xdmf_grid(groups_[0], k, "      ");
      continue;
    }
    // both groups at this frame: a spatial collection (ParaView shows it as a multiblock)
    x += fmt::format(
        "      <Grid Name=\"step_{}\" GridType=\"Collection\" CollectionType=\"Spatial\">\n"
        "        <Time Value=\"{:.17g}\"/>\n",
        groups_[0].frame_times[k].first, groups_[0].frame_times[k].second);
    for (const Group& g : groups_)
      if (k < g.frame_times.size()) x += xdmf_grid(g, k, "        ");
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
