#include "io/sphere_files.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include "core/error.hpp"
#include "io/output_files.hpp"
#include "io/text_files.hpp"

namespace sphlub {

using namespace textio;

// ---- LAMMPS data ------------------------------------------------------------------------------

namespace {

struct DataLine {
  std::size_t number;        // 1-based line number in the file
  std::string_view text;     // comment stripped, trimmed
  std::string_view comment;  // after '#', trimmed ("" if none)
};

bool is_section_keyword(const DataLine& l) {
  // Header and data lines start with a number; section keywords with a word.
  const auto tokens = split_ws(l.text);
  return !tokens.empty() && !parse_double(tokens[0]);
}

}  // namespace

LoadedSpheres read_lammps_data(const std::string& path) {
  const std::vector<std::string> raw = read_lines(path);
  if (raw.empty())
    throw InputError(path, "line 1", "the file is empty; expected a LAMMPS data file");
  std::vector<DataLine> lines;
  lines.reserve(raw.size());
  for (std::size_t i = 1; i < raw.size(); ++i) {  // line 1 is the title, skipped like LAMMPS
    std::string_view s = raw[i];
    std::string_view comment;
    if (const auto h = s.find('#'); h != std::string_view::npos) {
      comment = trim(s.substr(h + 1));
      s = s.substr(0, h);
    }
    lines.push_back({i + 1, trim(s), comment});
  }

  // ---- header ----
  std::optional<std::int64_t> n_atoms, n_types;
  std::array<bool, 3> box_given{};
  Vec3 lo(-0.5, -0.5, -0.5), hi(0.5, 0.5, 0.5);  // LAMMPS defaults
  std::size_t pos = 0;
  for (; pos < lines.size(); ++pos) {
    const DataLine& l = lines[pos];
    if (l.text.empty()) continue;
    if (is_section_keyword(l)) break;
    const auto key = fmt::format("header line {}", l.number);
    const auto t = split_ws(l.text);
    if (t.size() == 2 && t[1] == "atoms") {
      const auto v = parse_int(t[0]);
      if (!v || *v < 0)
        throw InputError(path, key,
                         fmt::format("atom count '{}' is not allowed: need an "
                                     "integer >= 0",
                                     t[0]));
      n_atoms = *v;
    } else if (t.size() == 3 && t[1] == "atom" && t[2] == "types") {
      const auto v = parse_int(t[0]);
      if (!v || *v < 1)
        throw InputError(path, key,
                         fmt::format("atom type count '{}' is not allowed: need an "
                                     "integer >= 1",
                                     t[0]));
      n_types = *v;
    } else if (t.size() == 4 &&
               ((t[2] == "xlo" && t[3] == "xhi") || (t[2] == "ylo" && t[3] == "yhi") ||
                (t[2] == "zlo" && t[3] == "zhi"))) {
      const int k = t[2][0] - 'x';
      const auto a = parse_double(t[0]), b = parse_double(t[1]);
      if (!a || !b || !std::isfinite(*a) || !std::isfinite(*b) || !(*a < *b))
        throw InputError(path, key,
                         fmt::format("box bounds '{} {}' are not allowed: need finite numbers "
                                     "with {} < {}",
                                     t[0], t[1], t[2], t[3]));
      lo[k] = *a;
      hi[k] = *b;
      box_given[static_cast<std::size_t>(k)] = true;
    } else if (t.size() == 6 && t[3] == "xy" && t[4] == "xz" && t[5] == "yz") {
      throw InputError(path, key,
                       "triclinic boxes ('xy xz yz' tilt factors) are not supported: only "
                       "orthogonal boxes");
    } else {
      throw InputError(path, key,
                       fmt::format("unsupported header line '{}'; allowed: 'N atoms', 'N atom "
                                   "types', 'xlo xhi', 'ylo yhi', 'zlo zhi' (atom_style sphere, "
                                   "orthogonal box)",
                                   l.text));
    }
  }
  if (!n_atoms) throw InputError(path, "header", "missing the 'N atoms' header line");
  // every atom needs its own line: a header count beyond the file's lines is refused before
  // anything is allocated for it
  if (static_cast<std::uint64_t>(*n_atoms) > lines.size())
    throw InputError(path, "header",
                     fmt::format("declares {} atoms but the file has only {} lines", *n_atoms,
                                 lines.size() + 1));

  // ---- sections ----
  struct AtomRecord {
    std::int64_t id;
    double diameter, density;
    Vec3 x;
  };
  struct VelocityRecord {
    Vec3 v, w;
    std::size_t line;
  };
  std::vector<AtomRecord> atoms;
  std::map<std::int64_t, std::size_t> atom_line;  // atom-ID -> line it was given on
  std::map<std::int64_t, VelocityRecord> velocities;
  bool have_atoms = false, have_velocities = false;

  // Reads the `count` data lines of a section, passing each with its tokens to `handle`.
  const auto read_section = [&](const std::string& name, std::int64_t count, auto&& handle) {
    std::int64_t got = 0;
    for (; got < count && pos < lines.size(); ++pos) {
      const DataLine& l = lines[pos];
      if (l.text.empty()) continue;
      if (is_section_keyword(l)) break;
      handle(l, split_ws(l.text), fmt::format("{}, line {}", name, l.number));
      ++got;
    }
    if (got < count) {
      throw InputError(path, name,
                       fmt::format("the section has {} data line(s) but the header declares {} "
                                   "(each section must have exactly that many)",
                                   got, count));
    }
  };
  const auto number = [&](std::string_view tok, const std::string& key, const char* what) {
    const auto v = parse_double(tok);
    if (!v || !std::isfinite(*v))
      throw InputError(path, key,
                       fmt::format("{} '{}' is not allowed: need a finite number", what, tok));
    return *v;
  };

  while (pos < lines.size()) {
    const DataLine& l = lines[pos];
    if (l.text.empty()) {
      ++pos;
      continue;
    }
    if (!is_section_keyword(l)) {
      throw InputError(path, fmt::format("line {}", l.number),
                       fmt::format("unexpected data line '{}': more lines than the section's "
                                   "declared count, or a data line outside any section",
                                   l.text));
    }
    const std::string name(l.text);
    const std::size_t keyword_line = l.number;
    ++pos;
    if (name == "Atoms") {
      if (have_atoms)
        throw InputError(path, fmt::format("Atoms, line {}", keyword_line),
                         "a second Atoms section; only one is allowed");
      if (!l.comment.empty() && l.comment != "sphere")
        throw InputError(path, fmt::format("Atoms, line {}", keyword_line),
                         fmt::format("atom style '{}' is not supported: only 'Atoms # sphere' "
                                     "(or no style comment)",
                                     l.comment));
      if (!n_types) throw InputError(path, "header", "missing the 'N atom types' header line");
      have_atoms = true;
      atoms.reserve(static_cast<std::size_t>(*n_atoms));
      read_section(
          "Atoms", *n_atoms, [&](const DataLine& dl, const auto& t, const std::string& key) {
            if (t.size() != 7 && t.size() != 10)
              throw InputError(
                  path, key,
                  fmt::format("expected 7 columns (atom-ID atom-type diameter density x "
                              "y z) or 10 (with image flags ix iy iz), got {}",
                              t.size()));
            const auto id = parse_int(t[0]);
            if (!id || *id < 1)
              throw InputError(path, key,
                               fmt::format("atom-ID '{}' is not allowed: need an integer "
                                           ">= 1",
                                           t[0]));
            const auto type = parse_int(t[1]);
            if (!type || *type < 1 || *type > *n_types)
              throw InputError(path, key,
                               fmt::format("atom-type '{}' is not allowed: need an "
                                           "integer from 1 to {} (the header's atom "
                                           "types)",
                                           t[1], *n_types));
            const double diameter = number(t[2], key, "diameter");
            if (!(diameter > 0.0))
              throw InputError(path, key,
                               fmt::format("diameter {} is not allowed: need diameter > 0", t[2]));
            const double density = number(t[3], key, "density");
            if (!(density > 0.0))
              throw InputError(path, key,
                               fmt::format("density {} is not allowed: need density > 0", t[3]));
            const Vec3 x(number(t[4], key, "x"), number(t[5], key, "y"), number(t[6], key, "z"));
            for (std::size_t c = 7; c < t.size(); ++c)
              if (!parse_int(t[c]))
                throw InputError(path, key,
                                 fmt::format("image flag '{}' is not allowed: need an "
                                             "integer",
                                             t[c]));
            if (const auto [it, fresh] = atom_line.emplace(*id, dl.number); !fresh)
              throw InputError(path, key,
                               fmt::format("atom-ID {} is duplicated (first on line {}); "
                                           "IDs must be unique",
                                           *id, it->second));
            atoms.push_back({*id, diameter, density, x});
          });
    } else if (name == "Velocities") {
      if (have_velocities)
        throw InputError(path, fmt::format("Velocities, line {}", keyword_line),
                         "a second Velocities section; only one is allowed");
      have_velocities = true;
      read_section(
          "Velocities", *n_atoms, [&](const DataLine& dl, const auto& t, const std::string& key) {
            if (t.size() != 7)
              throw InputError(path, key,
                               fmt::format("expected 7 columns (atom-ID vx vy vz wx wy "
                                           "wz) for atom_style sphere, got {}",
                                           t.size()));
            const auto id = parse_int(t[0]);
            if (!id || *id < 1)
              throw InputError(path, key,
                               fmt::format("atom-ID '{}' is not allowed: need an integer "
                                           ">= 1",
                                           t[0]));
            VelocityRecord r{
                Vec3(number(t[1], key, "vx"), number(t[2], key, "vy"), number(t[3], key, "vz")),
                Vec3(number(t[4], key, "wx"), number(t[5], key, "wy"), number(t[6], key, "wz")),
                dl.number};
            if (const auto [it, fresh] = velocities.emplace(*id, r); !fresh)
              throw InputError(path, key,
                               fmt::format("atom-ID {} is duplicated (first on line {}); "
                                           "IDs must be unique",
                                           *id, it->second.line));
          });
    } else if (name == "Masses") {
      // Per-type masses do not apply: atom_style sphere takes mass from diameter and density.
      if (!n_types) throw InputError(path, "header", "missing the 'N atom types' header line");
      read_section("Masses", *n_types, [](const DataLine&, const auto&, const std::string&) {});
    } else {
      throw InputError(
          path, fmt::format("line {}", keyword_line),
          fmt::format("unknown section '{}'; allowed: Atoms, Velocities, Masses", name));
    }
  }
  if (!have_atoms && *n_atoms > 0)
    throw InputError(
        path, "Atoms",
        fmt::format("missing the Atoms section; the header declares {} atoms", *n_atoms));
  for (const auto& [id, r] : velocities)
    if (!atom_line.count(id))
      throw InputError(path, fmt::format("Velocities, line {}", r.line),
                       fmt::format("atom-ID {} is not in the Atoms section", id));

  std::sort(atoms.begin(), atoms.end(),
            [](const AtomRecord& a, const AtomRecord& b) { return a.id < b.id; });
  LoadedSpheres out;
  out.has_box = box_given[0] || box_given[1] || box_given[2];
  out.box_lo = lo;
  out.box_hi = hi;
  for (const AtomRecord& a : atoms) {
    out.x.push_back(a.x);
    out.radius.push_back(0.5 * a.diameter);  // exact: halving only changes the exponent
    out.density.push_back(a.density);
    const auto it = velocities.find(a.id);
    out.v.push_back(it == velocities.end() ? Vec3::Zero() : it->second.v);
    out.omega.push_back(it == velocities.end() ? Vec3::Zero() : it->second.w);
  }
  return out;
}

void write_lammps_data(const std::string& path, const Box& box, const Spheres& s, double density) {
  check_sizes(s, "write_lammps_data");
  if (!(density > 0.0) || !std::isfinite(density))
    throw std::invalid_argument(fmt::format(
        "write_lammps_data: density {} is not allowed: LAMMPS needs density > 0", density));
  FilePtr f = open_for_writing(path);
  fmt::memory_buffer buf;
  auto out = std::back_inserter(buf);
  fmt::format_to(out, "LAMMPS data file written by sphlub {} (atom_style sphere)\n\n",
                 SPHLUB_VERSION);
  fmt::format_to(out, "{} atoms\n1 atom types\n\n", s.size());
  fmt::format_to(out, "0 {:.17g} xlo xhi\n0 {:.17g} ylo yhi\n0 {:.17g} zlo zhi\n\n", box.length.x(),
                 box.length.y(), box.length.z());
  // Sections are written only when non-empty: a section keyword must be followed by lines.
  if (s.size() == 0) {
    std::fwrite(buf.data(), 1, buf.size(), f.get());
    finish_writing(path, std::move(f));
    return;
  }
  fmt::format_to(out, "Atoms # sphere\n\n");
  for (std::size_t i = 0; i < s.size(); ++i) {
    fmt::format_to(out, "{} 1 {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", i + 1, 2.0 * s.radius[i],
                   density, s.x[i].x(), s.x[i].y(), s.x[i].z());
  }
  fmt::format_to(out, "\nVelocities\n\n");
  for (std::size_t i = 0; i < s.size(); ++i) {
    fmt::format_to(out, "{} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", i + 1, s.v[i].x(),
                   s.v[i].y(), s.v[i].z(), s.omega[i].x(), s.omega[i].y(), s.omega[i].z());
  }
  std::fwrite(buf.data(), 1, buf.size(), f.get());
  finish_writing(path, std::move(f));
}

}  // namespace sphlub
