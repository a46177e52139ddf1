#include "io/file_seal.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "core/error.hpp"

namespace sphlub {

namespace {

constexpr char kMagic[] = "sphlub sealed file 1\n";
constexpr unsigned char kHdf5Signature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};

// 64-bit FNV-1a of the stream from its current position to the end; n receives the length.
std::uint64_t fnv1a(std::istream& in, std::uint64_t& n) {
  std::uint64_t h = 14695981039346656037ull;
  n = 0;
  std::vector<char> buf(1 << 20);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    const std::streamsize got = in.gcount();
    for (std::streamsize k = 0; k < got; ++k) {
      h ^= static_cast<unsigned char>(buf[static_cast<std::size_t>(k)]);
      h *= 1099511628211ull;
    }
    n += static_cast<std::uint64_t>(got);
  }
  return h;
}

}  // namespace

void seal_file(const std::string& path) {
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, "", "cannot open the file to seal it");
    unsigned char head[8] = {0};
    in.read(reinterpret_cast<char*>(head), 8);
    if (in.gcount() == 8 && std::memcmp(head, kHdf5Signature, 8) == 0) {
      // no user block: prepend one (HDF5 finds its superblock at byte kSealBytes then)
      in.seekg(0);
      std::ostringstream all;
      all << in.rdbuf();
      in.close();
      std::ofstream out(path, std::ios::binary | std::ios::trunc);
      const std::string pad(kSealBytes, '\0');
      out.write(pad.data(), static_cast<std::streamsize>(pad.size()));
      const std::string data = all.str();
      out.write(data.data(), static_cast<std::streamsize>(data.size()));
      if (!out) throw InputError(path, "", "cannot write the file to seal it");
    }
  }
  std::uint64_t n = 0, h = 0;
  {
    std::ifstream in(path, std::ios::binary);
    in.seekg(static_cast<std::streamoff>(kSealBytes));
    if (!in) throw InputError(path, "", "shorter than its user block: cannot seal it");
    h = fnv1a(in, n);
  }
  std::string block = fmt::format("{}bytes {}\nfnv1a64 {:016x}\n", kMagic, n, h);
  block.resize(kSealBytes, '\0');
  std::fstream io(path, std::ios::binary | std::ios::in | std::ios::out);
  io.seekp(0);
  io.write(block.data(), static_cast<std::streamsize>(block.size()));
  io.flush();
  if (!io) throw InputError(path, "", "cannot write the seal");
}

void check_seal(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open for reading");
  std::string block(kSealBytes, '\0');
  in.read(block.data(), static_cast<std::streamsize>(kSealBytes));
  const auto refuse = [&](const std::string& why) { throw InputError(path, "checksum", why); };
  if (in.gcount() != static_cast<std::streamsize>(kSealBytes) ||
      block.compare(0, sizeof(kMagic) - 1, kMagic) != 0)
    refuse(
        "no sphlub seal in the file's first 512 bytes: not a file sphlub wrote as a checkpoint "
        "(or one of before 2026-12-24, without a seal), or its start is corrupt");
  unsigned long long n_stored = 0, h_stored = 0;
  if (std::sscanf(block.c_str() + sizeof(kMagic) - 1, "bytes %llu\nfnv1a64 %llx", &n_stored,
                  &h_stored) != 2)
    refuse("the seal is torn (its lines do not parse)");
  std::uint64_t n = 0;
  const std::uint64_t h = fnv1a(in, n);
  if (n != n_stored)
    refuse(
        fmt::format("the file holds {} bytes after its seal, the seal says {}: truncated or "
                    "extended since it was written",
                    n, n_stored));
  if (h != h_stored)
    refuse(
        fmt::format("the bytes do not match the checksum the writer stored ({:016x}, the file "
                    "gives {:016x}): the file is corrupt",
                    h_stored, h));
}

}  // namespace sphlub
