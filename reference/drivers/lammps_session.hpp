// A LAMMPS instance through its C library API (Debian's liblammps), shared by the reference
// driver (sphlub_ref_lammps) and the side-by-side benchmark (bench_vs_lammps). LAMMPS exits the
// process on its own errors; library calls that fail only report, so every call here checks and
// stops the program with the message. Serial (no MPI), screen off, log to the given file.
#pragma once
#include <lammps/library.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace sphlub {

class LammpsSession {
 public:
  // `who` prefixes error messages (the program's name).
  LammpsSession(const std::string& who, const std::string& log) : who_(who) {
    std::vector<std::string> args = {who, "-screen", "none", "-log", log, "-nocite"};
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    h_ = lammps_open_no_mpi(static_cast<int>(argv.size()), argv.data(), nullptr);
    if (!h_) {
      std::fprintf(stderr, "%s: cannot start LAMMPS\n", who_.c_str());
      std::exit(1);
    }
  }
  ~LammpsSession() { lammps_close(h_); }
  LammpsSession(const LammpsSession&) = delete;
  LammpsSession& operator=(const LammpsSession&) = delete;

  void cmd(const std::string& c) {
    lammps_command(h_, c.c_str());
    check(c);
  }
  void check(const std::string& what) {
    if (!lammps_has_error(h_)) return;
    char buf[1024];
    lammps_get_last_error_message(h_, buf, sizeof buf);
    std::fprintf(stderr, "%s: LAMMPS error on '%s': %s\n", who_.c_str(), what.c_str(), buf);
    std::exit(1);
  }
  // Per-atom property ordered by atom ID (count values per atom).
  std::vector<double> gather(const char* name, int count) {
    std::vector<double> out(static_cast<std::size_t>(count) * natoms());
    lammps_gather_atoms(h_, const_cast<char*>(name), 1, count, out.data());
    check(std::string("lammps_gather_atoms ") + name);
    return out;
  }
  void scatter(const char* name, int count, std::vector<double> data) {
    lammps_scatter_atoms(h_, const_cast<char*>(name), 1, count, data.data());
    check(std::string("lammps_scatter_atoms ") + name);
  }
  std::size_t natoms() { return static_cast<std::size_t>(lammps_get_natoms(h_)); }
  int version() { return lammps_version(h_); }
  void* handle() { return h_; }

 private:
  std::string who_;
  void* h_;
};

// Full-precision number for LAMMPS commands (std::to_string keeps 6 decimals only).
inline std::string lammps_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

inline std::vector<Vec3> to_vec3(const std::vector<double>& flat) {
  std::vector<Vec3> v(flat.size() / 3);
  for (std::size_t i = 0; i < v.size(); ++i)
    v[i] = Vec3(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
  return v;
}
inline std::vector<double> flatten(const std::vector<Vec3>& v) {
  std::vector<double> f;
  f.reserve(3 * v.size());
  for (const Vec3& x : v) f.insert(f.end(), {x.x(), x.y(), x.z()});
  return f;
}

}  // namespace sphlub
