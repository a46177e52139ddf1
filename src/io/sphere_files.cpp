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

namespace {

constexpr std::array<const char*, 10> kCsvColumns = {"x",  "y",  "z",  "radius", "vx",
                                                     "vy", "vz", "wx", "wy",     "wz"};
constexpr const char* kCsvHeader = "x,y,z,radius,vx,vy,vz,wx,wy,wz";

}  // namespace

// ---- CSV --------------------------------------------------------------------------------------

LoadedSpheres read_sphere_csv(const std::string& path) {
  const std::vector<std::string> lines = read_lines(path);
  LoadedSpheres out;
  bool header_seen = false;
  for (std::size_t li = 0; li < lines.size(); ++li) {
    const std::string_view line = trim(lines[li]);
    const std::size_t line_no = li + 1;
    if (line.empty() || line.front() == '#') continue;
    const std::vector<std::string_view> fields = split(line, ',');
    if (!header_seen) {
      bool ok = fields.size() == kCsvColumns.size();
      for (std::size_t c = 0; ok && c < fields.size(); ++c) ok = trim(fields[c]) == kCsvColumns[c];
      if (!ok) {
        throw InputError(path, fmt::format("line {}", line_no),
                         fmt::format("the header must be exactly '{}' (whitespace around fields "
                                     "allowed), got '{}'",
                                     kCsvHeader, line));
      }
      header_seen = true;
      continue;
    }
    if (fields.size() != kCsvColumns.size()) {
      throw InputError(path, fmt::format("line {}", line_no),
                       fmt::format("expected {} comma-separated fields ({}), got {}",
                                   kCsvColumns.size(), kCsvHeader, fields.size()));
    }
    std::array<double, 10> v{};
    for (std::size_t c = 0; c < fields.size(); ++c) {
      const std::string_view f = trim(fields[c]);
      const auto key = [&] { return fmt::format("line {}, column {}", line_no, kCsvColumns[c]); };
      const auto value = parse_double(f);
      if (!value)
        throw InputError(path, key(),
                         fmt::format("'{}' is not a number; allowed: a finite "
                                     "decimal number such as 1.5 or -2e-3",
                                     f));
      if (!std::isfinite(*value))
        throw InputError(path, key(),
                         fmt::format("'{}' is not finite; allowed: finite numbers only", f));
      v[c] = *value;
    }
    if (!(v[3] > 0.0)) {
      throw InputError(path, fmt::format("line {}, column radius", line_no),
                       fmt::format("radius {} is not allowed: need radius > 0", v[3]));
    }
    out.x.emplace_back(v[0], v[1], v[2]);
    out.radius.push_back(v[3]);
    out.v.emplace_back(v[4], v[5], v[6]);
    out.omega.emplace_back(v[7], v[8], v[9]);
  }
  if (!header_seen) {
    throw InputError(path, "line 1",
                     fmt::format("no header line found; the file must start (after '#' comment "
                                 "lines) with '{}'",
                                 kCsvHeader));
  }
  return out;
}

void write_sphere_csv(const std::string& path, const Spheres& s) {
  check_sizes(s, "write_sphere_csv");
  FilePtr f = open_for_writing(path);
  fmt::memory_buffer buf;
  fmt::format_to(std::back_inserter(buf), "{}\n", kCsvHeader);
  for (std::size_t i = 0; i < s.size(); ++i) {
    fmt::format_to(
        std::back_inserter(buf),
        "{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n",
        s.x[i].x(), s.x[i].y(), s.x[i].z(), s.radius[i], s.v[i].x(), s.v[i].y(), s.v[i].z(),
        s.omega[i].x(), s.omega[i].y(), s.omega[i].z());
  }
  std::fwrite(buf.data(), 1, buf.size(), f.get());
  finish_writing(path, std::move(f));
}

}  // namespace sphlub
