#include "io/text_files.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <system_error>

#include "core/error.hpp"
#include "io/output_files.hpp"

namespace sphlub::textio {

std::string_view trim(std::string_view s) {
  const auto is_space = [](char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
  };
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t p = s.find(sep, start);
    out.push_back(
        s.substr(start, p == std::string_view::npos ? std::string_view::npos : p - start));
    if (p == std::string_view::npos) return out;
    start = p + 1;
  }
}

std::vector<std::string_view> split_ws(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r')) ++i;
    std::size_t j = i;
    while (j < s.size() && !(s[j] == ' ' || s[j] == '\t' || s[j] == '\r')) ++j;
    if (j > i) out.push_back(s.substr(i, j - i));
    i = j;
  }
  return out;
}

// Whole-token parse; from_chars is locale-independent and correctly rounded, which the exact
// round trip of %.17g relies on. A leading '+' is accepted (from_chars alone rejects it).
std::optional<double> parse_double(std::string_view s) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double v = 0.0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  // Out of range: from_chars leaves v as it was, so strtod (in the "C" locale a program starts
  // in) tells an overflow (1e999: +-HUGE_VAL, non-finite for our purpose) from an underflow
  // (1e-400: 0 or a subnormal, the nearest double).
  if (ec == std::errc::result_out_of_range && p == s.data() + s.size()) {
    const double w = std::strtod(std::string(s).c_str(), nullptr);
    return std::abs(w) >= 1.0 ? std::copysign(std::numeric_limits<double>::infinity(), w) : w;
  }
  if (ec != std::errc() || p != s.data() + s.size() || s.empty()) return std::nullopt;
  return v;
}

std::optional<std::int64_t> parse_int(std::string_view s) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  std::int64_t v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || s.empty()) return std::nullopt;
  return v;
}

// All lines of a file; an unreadable file is an InputError naming it.
std::vector<std::string> read_lines(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path, "", "is a directory, not a file: give the path of the sphere file");
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError(path, "",
                     fmt::format("cannot open the file for reading ({})", std::strerror(errno)));
  }
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  if (in.bad()) throw InputError(path, "", "read error while reading the file");
  return lines;
}

// Writers write to a temporary beside `path` and rename it into place when complete.
FilePtr open_for_writing(const std::string& path) {
  FilePtr f(std::fopen(temporary_name(path).c_str(), "wb"));
  if (!f) {
    throw InputError(path, "",
                     fmt::format("cannot open the file for writing ({})", std::strerror(errno)));
  }
  return f;
}

void finish_writing(const std::string& path, FilePtr f) {
  // A full disk shows up only as a stream error or at close.
  const bool failed = std::ferror(f.get()) != 0;
  const int rc = std::fclose(f.release());
  move_into_place(temporary_name(path), path, failed || rc != 0);
}

void check_sizes(const Spheres& s, const char* who) {
  const std::size_t n = s.x.size();
  if (s.v.size() != n || s.omega.size() != n || s.radius.size() != n)
    throw std::invalid_argument(
        fmt::format("{}: Spheres arrays differ in length (x {}, v {}, omega {}, radius {})", who, n,
                    s.v.size(), s.omega.size(), s.radius.size()));
}

}  // namespace sphlub::textio
