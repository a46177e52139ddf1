// A checksum sealed into an HDF5 file's user block, checked before the HDF5 library reads the
// file. libhdf5 trusts its own metadata: a corrupt file can make it allocate 1e19 bytes or read
// past a buffer inside the library (both found by fuzz/fuzz_checkpoint.cpp, issue 18), which no
// check in sphlub's readers can prevent. A file sphlub wrote and sealed is read only if every byte
// after the user block is the one written. The user block (HDF5's, ignored by every HDF5 reader,
// h5py included) is kSealBytes long and holds ASCII lines, NUL padded:
//   sphlub sealed file 1
//   bytes N            (the length of the HDF5 data after the user block)
//   fnv1a64 XXXXXXXXXXXXXXXX   (64-bit FNV-1a of those N bytes, hexadecimal)
#pragma once
#include <cstddef>
#include <string>

namespace sphlub {

inline constexpr std::size_t kSealBytes = 512;

// Writes the seal of `path`, an HDF5 file created with a user block of kSealBytes
// (h5::File::Mode::kTruncate with userblock = kSealBytes); a file without a user block (its HDF5
// signature at byte 0) gets one first (the whole file is rewritten).
void seal_file(const std::string& path);

// Throws InputError(path, "checksum", ...) unless `path` carries a seal that matches its bytes
// (a missing, foreign or torn seal, a truncated, extended or altered file).
void check_seal(const std::string& path);

}  // namespace sphlub
