// A small RAII wrapper over the HDF5 C API for the files sphlub writes and reads: reference data
// (data/reference/*.h5) now, trajectories later. Datasets are row-major arrays of double or int64
// with any rank; attributes are strings or doubles on groups or datasets. Intermediate groups are
// created on write. Every failure throws InputError naming the file and the object path.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace sphlub::h5 {

class File {
 public:
  enum class Mode { kRead, kTruncate, kReadWrite };  // kReadWrite: an existing file
  // kTruncate with userblock > 0: the file starts with that many bytes HDF5 leaves alone (a
  // power of two >= 512; io/file_seal.hpp keeps a checksum there)
  File(const std::string& path, Mode mode, std::size_t userblock = 0);
  ~File();
  File(const File&) = delete;
  File& operator=(const File&) = delete;

  const std::string& path() const { return path_; }
  bool exists(const std::string& object) const;
  // Names of the members of a group, sorted.
  std::vector<std::string> members(const std::string& group) const;

  void write(const std::string& dataset, const std::vector<double>& data,
             const std::vector<std::size_t>& dims);
  void write(const std::string& dataset, const std::vector<std::int64_t>& data,
             const std::vector<std::size_t>& dims);
  void write(const std::string& dataset, const std::vector<Vec3>& data);  // n x 3
  // a variable-length UTF-8 string (what h5py returns as str: H5MD trajectories)
  void write_attr(const std::string& object, const std::string& name, const std::string& value);
  // a fixed-length, null-padded string (checkpoints: read back without HDF5's variable-length
  // machinery, which a corrupt file can crash)
  void write_attr_fixed(const std::string& object, const std::string& name,
                        const std::string& value);
  void write_attr(const std::string& object, const std::string& name, double value);
  void write_attr_int(const std::string& object, const std::string& name, std::int64_t value);
  void write_attr(const std::string& object, const std::string& name,
                  const std::vector<std::int64_t>& values);
  // string array attribute (scalar = true: one string, as a scalar attribute)
  void write_attr(const std::string& object, const std::string& name,
                  const std::vector<std::string>& values, bool scalar = false);
  void write_string(const std::string& dataset, const std::string& text);  // scalar string
  // `creation_order`: readers that honour it (h5py) list its members in the order they were
  // created, not by name.
  void make_group(const std::string& group, bool creation_order = false);

  // Time series: an extendible dataset of frames of shape frame_dims ({} for scalars), chunked
  // by frame, that append() grows by one frame.
  void create_series(const std::string& dataset, bool integer,
                     const std::vector<std::size_t>& frame_dims);
  void append(const std::string& dataset, const std::vector<double>& frame);
  void append(const std::string& dataset, const std::vector<std::int64_t>& frame);
  // Truncates a time series to its first `frames` frames (a restart drops the frames written
  // after its checkpoint).
  void truncate(const std::string& dataset, std::size_t frames);
  // Writes HDF5's buffers to disk, so that a killed process leaves every frame so far readable.
  void flush();

  // Reads a whole dataset; `dims` (if given) receives its shape.
  std::vector<double> read_double(const std::string& dataset,
                                  std::vector<std::size_t>* dims = nullptr) const;
  std::vector<std::int64_t> read_int(const std::string& dataset,
                                     std::vector<std::size_t>* dims = nullptr) const;
  std::vector<Vec3> read_vec3(const std::string& dataset) const;
  // `variable_ok` = false refuses a variable-length string before reading it (InputError):
  // files that sphlub writes fixed-length (checkpoints) need no trust in a heap reference.
  std::string read_attr_string(const std::string& object, const std::string& name,
                               bool variable_ok = true) const;
  std::string read_string(const std::string& dataset) const;  // as written by write_string
  double read_attr_double(const std::string& object, const std::string& name) const;
  bool has_attr(const std::string& object, const std::string& name) const;
  // Whether attribute `name` (which must exist) is a variable-length string (nothing is read).
  bool attr_is_variable_string(const std::string& object, const std::string& name) const;

 private:
  [[noreturn]] void fail(const std::string& object, const std::string& what) const;
  // H5Aopen_by_name of an attribute that must exist (its id, for the caller to close)
  std::int64_t open_attr(const std::string& object, const std::string& name) const;
  // type: an HDF5 native type id (hid_t, kept out of this header)
  void write_scalar_attr(const std::string& object, const std::string& name, std::int64_t type,
                         const void* value);
  std::string path_;
  std::int64_t id_ = -1;
};

}  // namespace sphlub::h5
