#include "reference/ref_data.hpp"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>

#include "core/error.hpp"

namespace sphlub::refdata {

std::string utc_now() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

void write_provenance(h5::File& f, const Provenance& p) {
  f.make_group("/provenance");
  f.write_attr("/provenance", "code", p.code);
  f.write_attr("/provenance", "code_version", p.code_version);
  f.write_attr("/provenance", "command", p.command);
  f.write_attr("/provenance", "seed", static_cast<double>(p.seed));
  f.write_attr("/provenance", "date", p.date);
  f.write_attr("/provenance", "generator", std::string("sphlub ") + SPHLUB_VERSION);
  f.write_attr("/provenance", "notes", p.notes);
}

Provenance read_provenance(const h5::File& f) {
  Provenance p;
  p.code = f.read_attr_string("/provenance", "code");
  p.code_version = f.read_attr_string("/provenance", "code_version");
  p.command = f.read_attr_string("/provenance", "command");
  p.seed = static_cast<std::int64_t>(f.read_attr_double("/provenance", "seed"));
  p.date = f.read_attr_string("/provenance", "date");
  p.notes = f.read_attr_string("/provenance", "notes");
  return p;
}

void write_config(h5::File& f, const Box& box, const Spheres& s) {
  f.write("/config/box_length", std::vector<double>{box.length.x(), box.length.y(), box.length.z()},
          {3});
  f.write("/config/periodic",
          std::vector<std::int64_t>{box.periodic[0], box.periodic[1], box.periodic[2]}, {3});
  f.write("/config/radius", s.radius, {s.size()});
  f.write("/config/x", s.x);
  f.write("/config/v", s.v);
  f.write("/config/omega", s.omega);
}

Config read_config(const h5::File& f) {
  Config c;
  const std::vector<double> L = f.read_double("/config/box_length");
  const std::vector<std::int64_t> per = f.read_int("/config/periodic");
  if (L.size() != 3 || per.size() != 3) throw InputError(f.path(), "/config", "bad box");
  c.box.length = Vec3(L[0], L[1], L[2]);
  for (int k = 0; k < 3; ++k) c.box.periodic[k] = per[k] != 0;
  Spheres& s = c.spheres;
  s.x = f.read_vec3("/config/x");
  s.v = f.read_vec3("/config/v");
  s.omega = f.read_vec3("/config/omega");
  s.radius = f.read_double("/config/radius");
  const std::size_t n = s.x.size();
  if (s.v.size() != n || s.omega.size() != n || s.radius.size() != n)
    throw InputError(f.path(), "/config", "x, v, omega and radius differ in length");
  s.mass.assign(n, 1.0);
  s.inertia.assign(n, 0.4);
  return c;
}

void write_pairs(h5::File& f, const std::string& name, const PairList& p) {
  const std::string g = "/pairs/" + name;
  std::vector<std::int64_t> ij;
  ij.reserve(2 * p.ij.size());
  for (const IndexPair& q : p.ij) ij.insert(ij.end(), {q.i, q.j});
  f.write(g + "/ij", ij, {p.ij.size(), 2});
  f.write(g + "/dist", p.dist, {p.dist.size()});
  f.write_attr(g, "cutoff", p.cutoff);
}

PairList read_pairs(const h5::File& f, const std::string& name) {
  const std::string g = "/pairs/" + name;
  PairList p;
  p.cutoff = f.read_attr_double(g, "cutoff");
  std::vector<std::size_t> dims;
  const std::vector<std::int64_t> ij = f.read_int(g + "/ij", &dims);
  p.dist = f.read_double(g + "/dist");
  const std::size_t m = dims.empty() ? 0 : dims[0];
  if (m != p.dist.size()) throw InputError(f.path(), g, "ij and dist differ in length");
  for (std::size_t k = 0; k < m; ++k)
    p.ij.push_back({static_cast<int>(ij[2 * k]), static_cast<int>(ij[2 * k + 1])});
  return p;
}

std::vector<std::string> files_with_prefix(const std::string& dir, const std::string& prefix) {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.starts_with(prefix) && name.ends_with(".h5")) files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

double max_relative_deviation(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double dmax = 0.0, bmax = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    dmax = std::max(dmax, (a[i] - b[i]).norm());
    bmax = std::max(bmax, b[i].norm());
  }
  if (a.size() != b.size()) return 1.0;
  return bmax > 0.0 ? dmax / bmax : dmax;
}

}  // namespace sphlub::refdata
