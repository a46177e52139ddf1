#include "io/hdf5_file.hpp"

#include <hdf5.h>

#include <algorithm>
#include <limits>

#include "core/error.hpp"

namespace sphlub::h5 {
namespace {

// HDF5 prints its own error stack by default; the errors are reported as InputError instead.
void silence() {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

struct Handle {  // closes any HDF5 object id on scope exit
  hid_t id;
  herr_t (*close)(hid_t);
  ~Handle() {
    if (id >= 0) close(id);
  }
};

// The element count of a shape; SIZE_MAX when it overflows (a corrupt file's dimensions).
std::size_t product(const std::vector<std::size_t>& dims) {
  std::size_t n = 1;
  for (std::size_t d : dims) {
    if (d != 0 && n > std::numeric_limits<std::size_t>::max() / d)
      return std::numeric_limits<std::size_t>::max();
    n *= d;
  }
  return n;
}

// Elements in the dataspace of an attribute or dataset (-1 if it cannot be read).
long long element_count(hid_t space) {
  return static_cast<long long>(H5Sget_simple_extent_npoints(space));
}

}  // namespace

File::File(const std::string& path, Mode mode, std::size_t userblock) : path_(path) {
  silence();
  hid_t id = -1;
  if (mode == Mode::kRead) {
    id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  } else if (mode == Mode::kReadWrite) {
    id = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  } else {
    Handle fcpl{H5Pcreate(H5P_FILE_CREATE), H5Pclose};
    if (userblock > 0) H5Pset_userblock(fcpl.id, static_cast<hsize_t>(userblock));
    id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.id, H5P_DEFAULT);
  }
  if (id < 0)
    throw InputError(path, "",
                     mode == Mode::kRead        ? "cannot open as an HDF5 file for reading"
                     : mode == Mode::kReadWrite ? "cannot open as an HDF5 file for appending"
                                                : "cannot create the HDF5 file");
  id_ = id;
}

File::~File() {
  if (id_ >= 0) H5Fclose(static_cast<hid_t>(id_));
}

void File::fail(const std::string& object, const std::string& what) const {
  throw InputError(path_, object, what);
}

bool File::exists(const std::string& object) const {
  if (object == "/" || object.empty()) return true;
  // Check each prefix so that a missing intermediate group is not an error.
  std::size_t pos = 0;
  while (true) {
    pos = object.find('/', pos + 1);
    const std::string prefix = object.substr(0, pos);
    if (!prefix.empty() && H5Lexists(static_cast<hid_t>(id_), prefix.c_str(), H5P_DEFAULT) <= 0)
      return false;
    if (pos == std::string::npos) return true;
  }
}

std::vector<std::string> File::members(const std::string& group) const {
  Handle g{H5Gopen2(static_cast<hid_t>(id_), group.c_str(), H5P_DEFAULT), H5Gclose};
  if (g.id < 0) fail(group, "no such group");
  H5G_info_t info;
  H5Gget_info(g.id, &info);
  std::vector<std::string> names;
  for (hsize_t k = 0; k < info.nlinks; ++k) {
    const ssize_t len =
        H5Lget_name_by_idx(g.id, ".", H5_INDEX_NAME, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT);
    std::string name(static_cast<std::size_t>(len), '\0');
    H5Lget_name_by_idx(g.id, ".", H5_INDEX_NAME, H5_ITER_INC, k, name.data(), name.size() + 1,
                       H5P_DEFAULT);
    names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  return names;
}

void File::make_group(const std::string& group, bool creation_order) {
  if (exists(group)) return;
  Handle lcpl{H5Pcreate(H5P_LINK_CREATE), H5Pclose};
  H5Pset_create_intermediate_group(lcpl.id, 1);
  Handle gcpl{H5Pcreate(H5P_GROUP_CREATE), H5Pclose};
  if (creation_order)
    H5Pset_link_creation_order(gcpl.id, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
  Handle g{H5Gcreate2(static_cast<hid_t>(id_), group.c_str(), lcpl.id, gcpl.id, H5P_DEFAULT),
           H5Gclose};
  if (g.id < 0) fail(group, "cannot create the group");
}

namespace {

template <class T>
void write_array(hid_t file, const std::string& path, const std::string& name, hid_t type,
                 const std::vector<T>& data, const std::vector<std::size_t>& dims) {
  if (product(dims) != data.size())
    throw InputError(path, name, "dataset shape does not match its data size");
  std::vector<hsize_t> hd(dims.begin(), dims.end());
  Handle space{H5Screate_simple(static_cast<int>(hd.size()), hd.data(), nullptr), H5Sclose};
  Handle lcpl{H5Pcreate(H5P_LINK_CREATE), H5Pclose};
  H5Pset_create_intermediate_group(lcpl.id, 1);
  Handle ds{H5Dcreate2(file, name.c_str(), type, space.id, lcpl.id, H5P_DEFAULT, H5P_DEFAULT),
            H5Dclose};
  if (ds.id < 0) throw InputError(path, name, "cannot create the dataset (does it exist?)");
  if (!data.empty() && H5Dwrite(ds.id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0)
    throw InputError(path, name, "cannot write the dataset");
}

template <class T>
std::vector<T> read_array(hid_t file, const std::string& path, const std::string& name, hid_t type,
                          std::vector<std::size_t>* dims) {
  Handle ds{H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose};
  if (ds.id < 0) throw InputError(path, name, "no such dataset");
  Handle space{H5Dget_space(ds.id), H5Sclose};
  const int rank = H5Sget_simple_extent_ndims(space.id);
  std::vector<hsize_t> hd(static_cast<std::size_t>(std::max(rank, 0)));
  H5Sget_simple_extent_dims(space.id, hd.data(), nullptr);
  std::vector<std::size_t> d(hd.begin(), hd.end());
  // the shape comes from the file: before allocating for it, it must fit the bytes the file
  // stores for the dataset (unfiltered datasets store every element)
  const std::size_t n = product(d);
  Handle ftype{H5Dget_type(ds.id), H5Tclose};
  Handle dcpl{H5Dget_create_plist(ds.id), H5Pclose};
  const std::size_t elem = ftype.id >= 0 ? H5Tget_size(ftype.id) : 0;
  const bool unfiltered = dcpl.id >= 0 && H5Pget_nfilters(dcpl.id) == 0;
  if (n == std::numeric_limits<std::size_t>::max() ||
      (n > 0 && elem > 0 && n > std::numeric_limits<std::size_t>::max() / elem) ||
      (unfiltered && n > 0 &&
       static_cast<unsigned long long>(H5Dget_storage_size(ds.id)) < n * elem &&
       n * elem > (std::size_t{1} << 20)))
    throw InputError(path, name,
                     "the dataset's shape does not fit the data the file stores (a corrupt "
                     "file?)");
  std::vector<T> data(n);
  if (!data.empty() && H5Dread(ds.id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0)
    throw InputError(path, name, "cannot read the dataset as this type");
  if (dims) *dims = d;
  return data;
}

}  // namespace

void File::write(const std::string& dataset, const std::vector<double>& data,
                 const std::vector<std::size_t>& dims) {
  write_array(static_cast<hid_t>(id_), path_, dataset, H5T_NATIVE_DOUBLE, data, dims);
}
void File::write(const std::string& dataset, const std::vector<std::int64_t>& data,
                 const std::vector<std::size_t>& dims) {
  write_array(static_cast<hid_t>(id_), path_, dataset, H5T_NATIVE_INT64, data, dims);
}
void File::write(const std::string& dataset, const std::vector<Vec3>& data) {
  std::vector<double> flat;
  flat.reserve(3 * data.size());
  for (const Vec3& v : data) flat.insert(flat.end(), {v.x(), v.y(), v.z()});
  write(dataset, flat, {data.size(), 3});
}

std::vector<double> File::read_double(const std::string& dataset,
                                      std::vector<std::size_t>* dims) const {
  return read_array<double>(static_cast<hid_t>(id_), path_, dataset, H5T_NATIVE_DOUBLE, dims);
}
std::vector<std::int64_t> File::read_int(const std::string& dataset,
                                         std::vector<std::size_t>* dims) const {
  return read_array<std::int64_t>(static_cast<hid_t>(id_), path_, dataset, H5T_NATIVE_INT64, dims);
}
std::vector<Vec3> File::read_vec3(const std::string& dataset) const {
  std::vector<std::size_t> dims;
  const std::vector<double> flat = read_double(dataset, &dims);
  if (dims.size() != 2 || dims[1] != 3) fail(dataset, "expected an n x 3 dataset");
  std::vector<Vec3> out(dims[0]);
  for (std::size_t i = 0; i < dims[0]; ++i)
    out[i] = Vec3(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
  return out;
}

// Strings are stored variable-length UTF-8 (what h5py returns as str, and what readers such as
// MDAnalysis compare against).
void File::write_attr(const std::string& object, const std::string& name,
                      const std::string& value) {
  write_attr(object, name, std::vector<std::string>{value}, true);
}

void File::write_attr(const std::string& object, const std::string& name, double value) {
  write_scalar_attr(object, name, static_cast<std::int64_t>(H5T_NATIVE_DOUBLE), &value);
}

void File::write_attr_int(const std::string& object, const std::string& name, std::int64_t value) {
  write_scalar_attr(object, name, static_cast<std::int64_t>(H5T_NATIVE_INT64), &value);
}

void File::write_scalar_attr(const std::string& object, const std::string& name, std::int64_t type,
                             const void* value) {
  if (!exists(object)) make_group(object);
  Handle space{H5Screate(H5S_SCALAR), H5Sclose};
  H5Adelete_by_name(static_cast<hid_t>(id_), object.c_str(), name.c_str(), H5P_DEFAULT);
  Handle a{
      H5Acreate_by_name(static_cast<hid_t>(id_), object.c_str(), name.c_str(),
                        static_cast<hid_t>(type), space.id, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
      H5Aclose};
  if (a.id < 0) fail(object, "cannot create attribute '" + name + "'");
  H5Awrite(a.id, static_cast<hid_t>(type), value);
}

bool File::has_attr(const std::string& object, const std::string& name) const {
  return exists(object) &&
         H5Aexists_by_name(static_cast<hid_t>(id_), object.c_str(), name.c_str(), H5P_DEFAULT) > 0;
}

std::int64_t File::open_attr(const std::string& object, const std::string& name) const {
  const hid_t a = H5Aopen_by_name(static_cast<hid_t>(id_), object.c_str(), name.c_str(),
                                  H5P_DEFAULT, H5P_DEFAULT);
  if (a < 0) fail(object, "no attribute '" + name + "'");
  return a;
}

bool File::attr_is_variable_string(const std::string& object, const std::string& name) const {
  const Handle a{static_cast<hid_t>(open_attr(object, name)), H5Aclose};
  Handle type{H5Aget_type(a.id), H5Tclose};
  return H5Tget_class(type.id) == H5T_STRING && H5Tis_variable_str(type.id) > 0;
}

std::string File::read_attr_string(const std::string& object, const std::string& name,
                                   bool variable_ok) const {
  const Handle a{static_cast<hid_t>(open_attr(object, name)), H5Aclose};
  Handle type{H5Aget_type(a.id), H5Tclose};
  if (H5Tget_class(type.id) != H5T_STRING) fail(object, "attribute '" + name + "' is not a string");
  {
    Handle space{H5Aget_space(a.id), H5Sclose};
    if (element_count(space.id) != 1)
      fail(object, "attribute '" + name + "' is not a single string");
  }
  if (H5Tis_variable_str(type.id) > 0) {
    if (!variable_ok)
      fail(object, "attribute '" + name +
                       "' is a variable-length string; this file's strings are fixed-length");
    char* p = nullptr;
    Handle mem{H5Tcopy(H5T_C_S1), H5Tclose};
    H5Tset_size(mem.id, H5T_VARIABLE);
    H5Tset_cset(mem.id, H5Tget_cset(type.id));
    if (H5Aread(a.id, mem.id, &p) < 0 || !p) fail(object, "cannot read attribute '" + name + "'");
    std::string out(p);
    H5free_memory(p);
    return out;
  }
  std::string s(H5Tget_size(type.id), '\0');
  if (H5Aread(a.id, type.id, s.data()) < 0) fail(object, "cannot read attribute '" + name + "'");
  s.erase(std::find(s.begin(), s.end(), '\0'), s.end());
  return s;
}

std::string File::read_string(const std::string& dataset) const {
  Handle ds{H5Dopen2(static_cast<hid_t>(id_), dataset.c_str(), H5P_DEFAULT), H5Dclose};
  if (ds.id < 0) fail(dataset, "no such dataset");
  Handle type{H5Dget_type(ds.id), H5Tclose};
  if (H5Tget_class(type.id) != H5T_STRING || H5Tis_variable_str(type.id) > 0)
    fail(dataset, "not a fixed-length string dataset");
  {
    Handle space{H5Dget_space(ds.id), H5Sclose};
    if (element_count(space.id) != 1) fail(dataset, "not a single string");
  }
  std::string s(H5Tget_size(type.id), '\0');
  if (H5Dread(ds.id, type.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, s.data()) < 0)
    fail(dataset, "cannot read the string");
  s.erase(std::find(s.begin(), s.end(), '\0'), s.end());
  return s;
}

double File::read_attr_double(const std::string& object, const std::string& name) const {
  const Handle a{static_cast<hid_t>(open_attr(object, name)), H5Aclose};
  {
    Handle space{H5Aget_space(a.id), H5Sclose};
    if (element_count(space.id) != 1) fail(object, "attribute '" + name + "' is not one number");
  }
  double v = 0.0;
  if (H5Aread(a.id, H5T_NATIVE_DOUBLE, &v) < 0)
    fail(object, "attribute '" + name + "' not numeric");
  return v;
}

void File::write_attr(const std::string& object, const std::string& name,
                      const std::vector<std::int64_t>& values) {
  if (!exists(object)) make_group(object);
  const hsize_t n = values.size();
  Handle space{H5Screate_simple(1, &n, nullptr), H5Sclose};
  H5Adelete_by_name(static_cast<hid_t>(id_), object.c_str(), name.c_str(), H5P_DEFAULT);
  Handle a{H5Acreate_by_name(static_cast<hid_t>(id_), object.c_str(), name.c_str(),
                             H5T_NATIVE_INT64, space.id, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
           H5Aclose};
  if (a.id < 0) fail(object, "cannot create attribute '" + name + "'");
  H5Awrite(a.id, H5T_NATIVE_INT64, values.data());
}

void File::write_attr(const std::string& object, const std::string& name,
                      const std::vector<std::string>& values, bool scalar) {
  if (!exists(object)) make_group(object);
  Handle type{H5Tcopy(H5T_C_S1), H5Tclose};
  H5Tset_size(type.id, H5T_VARIABLE);
  H5Tset_cset(type.id, H5T_CSET_UTF8);
  const hsize_t n = values.size();
  Handle space{scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr), H5Sclose};
  H5Adelete_by_name(static_cast<hid_t>(id_), object.c_str(), name.c_str(), H5P_DEFAULT);
  Handle a{H5Acreate_by_name(static_cast<hid_t>(id_), object.c_str(), name.c_str(), type.id,
                             space.id, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
           H5Aclose};
  if (a.id < 0) fail(object, "cannot create attribute '" + name + "'");
  std::vector<const char*> ptrs;
  for (const std::string& v : values) ptrs.push_back(v.c_str());
  H5Awrite(a.id, type.id, ptrs.data());
}

void File::write_attr_fixed(const std::string& object, const std::string& name,
                            const std::string& value) {
  if (!exists(object)) make_group(object);
  Handle type{H5Tcopy(H5T_C_S1), H5Tclose};
  H5Tset_size(type.id, std::max<std::size_t>(value.size(), 1));
  H5Tset_strpad(type.id, H5T_STR_NULLPAD);
  Handle space{H5Screate(H5S_SCALAR), H5Sclose};
  H5Adelete_by_name(static_cast<hid_t>(id_), object.c_str(), name.c_str(), H5P_DEFAULT);
  Handle a{H5Acreate_by_name(static_cast<hid_t>(id_), object.c_str(), name.c_str(), type.id,
                             space.id, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
           H5Aclose};
  if (a.id < 0) fail(object, "cannot create attribute '" + name + "'");
  const std::string buf = value.empty() ? std::string(1, '\0') : value;
  H5Awrite(a.id, type.id, buf.data());
}

void File::write_string(const std::string& dataset, const std::string& text) {
  Handle type{H5Tcopy(H5T_C_S1), H5Tclose};
  H5Tset_size(type.id, std::max<std::size_t>(text.size(), 1));
  H5Tset_strpad(type.id, H5T_STR_NULLPAD);
  Handle space{H5Screate(H5S_SCALAR), H5Sclose};
  Handle lcpl{H5Pcreate(H5P_LINK_CREATE), H5Pclose};
  H5Pset_create_intermediate_group(lcpl.id, 1);
  Handle ds{H5Dcreate2(static_cast<hid_t>(id_), dataset.c_str(), type.id, space.id, lcpl.id,
                       H5P_DEFAULT, H5P_DEFAULT),
            H5Dclose};
  if (ds.id < 0) fail(dataset, "cannot create the string dataset");
  const std::string buf = text.empty() ? std::string(1, '\0') : text;
  H5Dwrite(ds.id, type.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data());
}

void File::create_series(const std::string& dataset, bool integer,
                         const std::vector<std::size_t>& frame_dims) {
  std::vector<hsize_t> dims{0}, maxdims{H5S_UNLIMITED}, chunk{1};
  for (std::size_t d : frame_dims) {
    dims.push_back(d);
    maxdims.push_back(d);
    chunk.push_back(std::max<std::size_t>(d, 1));
  }
  // small frames (scalars, 3-vectors) are chunked many frames at a time
  const std::size_t frame = std::max<std::size_t>(product(frame_dims), 1);
  chunk[0] = std::max<std::size_t>(1, 256 / frame);
  Handle space{H5Screate_simple(static_cast<int>(dims.size()), dims.data(), maxdims.data()),
               H5Sclose};
  Handle dcpl{H5Pcreate(H5P_DATASET_CREATE), H5Pclose};
  H5Pset_chunk(dcpl.id, static_cast<int>(chunk.size()), chunk.data());
  Handle lcpl{H5Pcreate(H5P_LINK_CREATE), H5Pclose};
  H5Pset_create_intermediate_group(lcpl.id, 1);
  Handle ds{H5Dcreate2(static_cast<hid_t>(id_), dataset.c_str(),
                       integer ? H5T_NATIVE_INT64 : H5T_NATIVE_DOUBLE, space.id, lcpl.id, dcpl.id,
                       H5P_DEFAULT),
            H5Dclose};
  if (ds.id < 0) fail(dataset, "cannot create the time series");
}

namespace {

template <class T>
void append_frame(hid_t file, const std::string& path, const std::string& name, hid_t type,
                  const std::vector<T>& frame) {
  Handle ds{H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose};
  if (ds.id < 0) throw InputError(path, name, "no such time series");
  Handle space{H5Dget_space(ds.id), H5Sclose};
  const int rank = H5Sget_simple_extent_ndims(space.id);
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.id, dims.data(), nullptr);
  std::vector<hsize_t> count = dims, start(dims.size(), 0);
  count[0] = 1;
  std::size_t frame_size = 1;
  for (std::size_t k = 1; k < dims.size(); ++k) frame_size *= dims[k];
  if (frame.size() != frame_size) throw InputError(path, name, "frame size does not match");
  start[0] = dims[0];
  dims[0] += 1;
  if (H5Dset_extent(ds.id, dims.data()) < 0) throw InputError(path, name, "cannot extend");
  Handle fspace{H5Dget_space(ds.id), H5Sclose};
  H5Sselect_hyperslab(fspace.id, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  Handle mspace{H5Screate_simple(rank, count.data(), nullptr), H5Sclose};
  if (H5Dwrite(ds.id, type, mspace.id, fspace.id, H5P_DEFAULT, frame.data()) < 0)
    throw InputError(path, name, "cannot write the frame");
}

}  // namespace

void File::append(const std::string& dataset, const std::vector<double>& frame) {
  append_frame(static_cast<hid_t>(id_), path_, dataset, H5T_NATIVE_DOUBLE, frame);
}
void File::append(const std::string& dataset, const std::vector<std::int64_t>& frame) {
  append_frame(static_cast<hid_t>(id_), path_, dataset, H5T_NATIVE_INT64, frame);
}

void File::truncate(const std::string& dataset, std::size_t frames) {
  Handle ds{H5Dopen2(static_cast<hid_t>(id_), dataset.c_str(), H5P_DEFAULT), H5Dclose};
  if (ds.id < 0) fail(dataset, "no such dataset");
  Handle space{H5Dget_space(ds.id), H5Sclose};
  const int rank = H5Sget_simple_extent_ndims(space.id);
  if (rank < 1) fail(dataset, "not a time series");
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.id, dims.data(), nullptr);
  if (frames >= dims[0]) return;
  dims[0] = frames;
  if (H5Dset_extent(ds.id, dims.data()) < 0) fail(dataset, "cannot truncate the time series");
}

void File::flush() {
  H5Fflush(static_cast<hid_t>(id_), H5F_SCOPE_GLOBAL);
}

}  // namespace sphlub::h5
