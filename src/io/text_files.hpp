// Text-file helpers of the sphere readers and writers (io/sphere_files: CSV, io/lammps_data.cpp:
// LAMMPS data): tokenising, exact number parsing, whole-file reading with errors that name the
// file, and writers that write to a temporary and rename it into place when complete.
#pragma once
#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/spheres.hpp"

namespace sphlub::textio {

// Without leading and trailing white space.
std::string_view trim(std::string_view s);
// The fields between `sep` (empty fields kept), and the white-space separated tokens.
std::vector<std::string_view> split(std::string_view s, char sep);
std::vector<std::string_view> split_ws(std::string_view s);
// A whole token as a number (locale-independent, correctly rounded; a leading '+' accepted;
// beyond the largest double = +-infinity, below the smallest = 0 or the subnormal strtod
// gives), or nullopt.
std::optional<double> parse_double(std::string_view s);
std::optional<std::int64_t> parse_int(std::string_view s);
// All lines of a file; a directory or an unreadable file is an InputError naming it.
std::vector<std::string> read_lines(const std::string& path);

// Closes the FILE on every path out of a writer.
struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;
// A writer opens the temporary beside `path`, and finish_writing renames it into place (or
// removes it and throws InputError if anything failed, a full disk included).
FilePtr open_for_writing(const std::string& path);
void finish_writing(const std::string& path, FilePtr f);
// std::invalid_argument if the Spheres arrays differ in length (a programming error).
void check_sizes(const Spheres& s, const char* who);

}  // namespace sphlub::textio
