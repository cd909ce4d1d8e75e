#include "hdf5_file.hpp"

#include <unistd.h>

#include <filesystem>

#include "zstd_filter.hpp"

namespace shearcell {
namespace {

constexpr unsigned kZstdLevel = 3;

H5Id dataset_props(int rank, const hsize_t* chunk) {
  H5Id dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  H5Pset_chunk(dcpl.get(), rank, chunk);
  H5Pset_obj_track_times(dcpl.get(), 0);  // no timestamps: same data, same bytes
  H5Pset_shuffle(dcpl.get());
  const unsigned level = kZstdLevel;
  H5Pset_filter(dcpl.get(), kZstdFilterId, H5Z_FLAG_MANDATORY, 1, &level);
  H5Pset_fletcher32(dcpl.get());  // a checksum per chunk, checked on every read
  return dcpl;
}

}  // namespace

void init_hdf5() {
  static const bool done = [] {
    // No library shutdown at exit: after a failed close (a full disk) HDF5 would close that
    // file again from its atexit handler and crash; the kernel releases everything anyway.
    H5dont_atexit();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    register_zstd_filter();
    return true;
  }();
  (void)done;
}

H5Id& H5Id::operator=(H5Id&& o) noexcept {
  if (this != &o) {
    reset();
    id_ = o.id_;
    close_ = o.close_;
    o.id_ = -1;
  }
  return *this;
}

void H5Id::reset() {
  if (id_ >= 0 && close_) close_(id_);
  id_ = -1;
}

namespace {

// Why a file could not be created in its directory, as far as the directory tells.
std::string why_not_creatable(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path();
  std::error_code ec;
  const fs::space_info space = fs::space(dir, ec);
  if (!ec && space.available < (std::uintmax_t{1} << 16))
    return "disk full or not writable (" + std::to_string(space.available) + " bytes free)";
  if (::access(dir.c_str(), W_OK) != 0) return "disk full or not writable (the directory is not)";
  return "disk full or not writable?";
}

}  // namespace

void Hdf5File::fail(const std::string& what) const {
  throw Hdf5Error(path_ + ": " + what);
}

Hdf5File Hdf5File::create(const std::string& path) {
  init_hdf5();
  Hdf5File f;
  f.path_ = path;
  // The 1.8 file format and later checksum their metadata too.
  H5Id fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_LATEST);
  H5Id fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
  H5Pset_obj_track_times(fcpl.get(), 0);
  f.file_ = H5Id(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()), H5Fclose);
  if (!f.file_.valid()) f.fail("cannot create HDF5 file: " + why_not_creatable(path));
  return f;
}

Hdf5File Hdf5File::open(const std::string& path, unsigned flags, const char* failure) {
  init_hdf5();
  Hdf5File f;
  f.path_ = path;
  f.file_ = H5Id(H5Fopen(path.c_str(), flags, H5P_DEFAULT), H5Fclose);
  if (!f.file_.valid()) f.fail(failure);
  return f;
}

Hdf5File Hdf5File::open_read(const std::string& path) {
  return open(path, H5F_ACC_RDONLY, "not a readable HDF5 file (truncated or corrupt?)");
}

Hdf5File Hdf5File::open_write(const std::string& path) {
  return open(path, H5F_ACC_RDWR, "cannot open HDF5 file for writing");
}

void Hdf5File::close() {
  // A failed H5Fclose (e.g. the disk is full when it flushes) has already released the id:
  // closing it a second time crashes inside HDF5.
  const hid_t id = file_.release();
  if (id >= 0 && H5Fclose(id) < 0) fail("closing failed (disk full or not writable?)");
}

void Hdf5File::create_group(const std::string& name) {
  H5Id gcpl(H5Pcreate(H5P_GROUP_CREATE), H5Pclose);
  H5Pset_obj_track_times(gcpl.get(), 0);
  H5Id g(H5Gcreate2(id(), name.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), H5Gclose);
  if (!g.valid()) fail("cannot create group " + name);
}

bool Hdf5File::exists(const std::string& name) const {
  return H5Lexists(id(), name.c_str(), H5P_DEFAULT) > 0;
}

void Hdf5File::write(const std::string& name, std::span<const double> v, std::size_t cols) {
  const int rank = cols == 0 ? 1 : 2;
  const hsize_t rows = cols == 0 ? v.size() : v.size() / cols;
  const hsize_t dims[2] = {rows, cols};
  H5Id space(H5Screate_simple(rank, dims, nullptr), H5Sclose);
  H5Id dcpl = dataset_props(rank, dims);
  H5Id ds(H5Dcreate2(id(), name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, dcpl.get(),
                     H5P_DEFAULT),
          H5Dclose);
  if (!ds.valid() ||
      H5Dwrite(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    fail("cannot write dataset " + name);
}

void Hdf5File::write(const std::string& name, const std::vector<std::uint8_t>& v) {
  const hsize_t dims[1] = {v.empty() ? 1 : v.size()};
  std::vector<std::uint8_t> data = v.empty() ? std::vector<std::uint8_t>{0} : v;
  H5Id space(H5Screate_simple(1, dims, nullptr), H5Sclose);
  H5Id dcpl = dataset_props(1, dims);
  H5Id ds(H5Dcreate2(id(), name.c_str(), H5T_STD_U8LE, space.get(), H5P_DEFAULT, dcpl.get(),
                     H5P_DEFAULT),
          H5Dclose);
  if (!ds.valid() ||
      H5Dwrite(ds.get(), H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0)
    fail("cannot write dataset " + name);
  attr(name, "length", static_cast<std::uint64_t>(v.size()));
}

void Hdf5File::write_text(const std::string& name, const std::string& text) {
  write(name, std::vector<std::uint8_t>(text.begin(), text.end()));
}

std::vector<double> Hdf5File::read_doubles(const std::string& name, std::size_t expect_rows,
                                           std::size_t cols) const {
  H5Id ds(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds.valid()) fail("missing dataset " + name);
  H5Id space(H5Dget_space(ds.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  hsize_t dims[2] = {0, 0};
  H5Sget_simple_extent_dims(space.get(), dims, nullptr);
  if (rank != (cols == 0 ? 1 : 2) || dims[0] != expect_rows || (cols != 0 && dims[1] != cols))
    fail("dataset " + name + " has the wrong shape");
  std::vector<double> v(expect_rows * (cols == 0 ? 1 : cols));
  if (H5Dread(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    fail("dataset " + name + " cannot be read (corrupt data?)");
  return v;
}

std::vector<std::uint8_t> Hdf5File::read_bytes(const std::string& name) const {
  H5Id ds(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds.valid()) fail("missing dataset " + name);
  H5Id space(H5Dget_space(ds.get()), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  std::vector<std::uint8_t> v(static_cast<std::size_t>(n < 0 ? 0 : n));
  if (H5Dread(ds.get(), H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    fail("dataset " + name + " cannot be read (corrupt data?)");
  const std::uint64_t length = attr_u64(name, "length");
  // Written as max(1, length) bytes (an empty text is one 0 byte): anything else is damage.
  if (length > v.size() || (length < v.size() && !(length == 0 && v.size() == 1)))
    fail("dataset " + name + " holds " + std::to_string(v.size()) +
         " bytes but its length attribute says " + std::to_string(length));
  v.resize(length);
  return v;
}

std::string Hdf5File::read_text(const std::string& name) const {
  const auto b = read_bytes(name);
  return std::string(b.begin(), b.end());
}

void Hdf5File::attr(const std::string& obj, const std::string& name, const std::string& value) {
  H5Id type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), value.empty() ? 1 : value.size());
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  H5Id space(H5Screate(H5S_SCALAR), H5Sclose);
  H5Id a(H5Acreate_by_name(id(), obj.c_str(), name.c_str(), type.get(), space.get(), H5P_DEFAULT,
                           H5P_DEFAULT, H5P_DEFAULT),
         H5Aclose);
  const std::string data = value.empty() ? std::string(1, '\0') : value;
  if (!a.valid() || H5Awrite(a.get(), type.get(), data.data()) < 0)
    fail("cannot write attribute " + obj + "@" + name);
}

void Hdf5File::write_scalar_attr(const std::string& obj, const std::string& name, hid_t file_type,
                                 hid_t mem_type, const void* value) {
  H5Id space(H5Screate(H5S_SCALAR), H5Sclose);
  H5Id a(H5Acreate_by_name(id(), obj.c_str(), name.c_str(), file_type, space.get(), H5P_DEFAULT,
                           H5P_DEFAULT, H5P_DEFAULT),
         H5Aclose);
  if (!a.valid() || H5Awrite(a.get(), mem_type, value) < 0)
    fail("cannot write attribute " + obj + "@" + name);
}

void Hdf5File::attr(const std::string& obj, const std::string& name, std::uint64_t value) {
  write_scalar_attr(obj, name, H5T_STD_U64LE, H5T_NATIVE_UINT64, &value);
}

void Hdf5File::attr(const std::string& obj, const std::string& name, double value) {
  write_scalar_attr(obj, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value);
}

std::string Hdf5File::attr_string(const std::string& obj, const std::string& name) const {
  H5Id a(H5Aopen_by_name(id(), obj.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.valid()) fail("missing attribute " + obj + "@" + name);
  H5Id type(H5Aget_type(a.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) > 0)
    fail("attribute " + obj + "@" + name + " is not a fixed-length string");
  std::string s(H5Tget_size(type.get()), '\0');
  if (H5Aread(a.get(), type.get(), s.data()) < 0) fail("cannot read attribute " + obj + "@" + name);
  while (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}

void Hdf5File::read_scalar_attr(const std::string& obj, const std::string& name, hid_t mem_type,
                                void* value) const {
  H5Id a(H5Aopen_by_name(id(), obj.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.valid() || H5Aread(a.get(), mem_type, value) < 0)
    fail("missing attribute " + obj + "@" + name);
}

std::uint64_t Hdf5File::attr_u64(const std::string& obj, const std::string& name) const {
  std::uint64_t v = 0;
  read_scalar_attr(obj, name, H5T_NATIVE_UINT64, &v);
  return v;
}

double Hdf5File::attr_double(const std::string& obj, const std::string& name) const {
  double v = 0;
  read_scalar_attr(obj, name, H5T_NATIVE_DOUBLE, &v);
  return v;
}

void Hdf5File::create_series(const std::string& name, hid_t type, std::size_t rows,
                             std::size_t cols) {
  const int rank = cols == 0 ? 2 : 3;
  const hsize_t dims[3] = {0, rows, cols}, maxdims[3] = {H5S_UNLIMITED, rows, cols};
  const hsize_t chunk[3] = {1, rows, cols};
  H5Id space(H5Screate_simple(rank, dims, maxdims), H5Sclose);
  H5Id dcpl = dataset_props(rank, chunk);
  H5Id ds(H5Dcreate2(id(), name.c_str(), type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
          H5Dclose);
  if (!ds.valid()) fail("cannot create dataset " + name);
}

void Hdf5File::append(const std::string& name, hid_t mem_type, const void* data, std::size_t rows,
                      std::size_t cols) {
  H5Id ds(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds.valid()) fail("missing dataset " + name);
  const int rank = cols == 0 ? 2 : 3;
  hsize_t dims[3] = {0, 0, 0};
  {
    H5Id space(H5Dget_space(ds.get()), H5Sclose);
    H5Sget_simple_extent_dims(space.get(), dims, nullptr);
  }
  const hsize_t frame = dims[0];
  dims[0] = frame + 1;
  if (H5Dset_extent(ds.get(), dims) < 0) fail("cannot extend dataset " + name);
  H5Id file_space(H5Dget_space(ds.get()), H5Sclose);
  const hsize_t start[3] = {frame, 0, 0}, count[3] = {1, rows, cols};
  H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr);
  H5Id mem_space(H5Screate_simple(rank, count, nullptr), H5Sclose);
  if (H5Dwrite(ds.get(), mem_type, mem_space.get(), file_space.get(), H5P_DEFAULT, data) < 0)
    fail("cannot append to dataset " + name);
}

namespace {

// Dimensions of a frame dataset [frames, rows(, cols)], checked against rows and cols.
hsize_t series_frames(hid_t ds, std::size_t rows, std::size_t cols, bool& ok) {
  H5Id space(H5Dget_space(ds), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  hsize_t dims[3] = {0, 0, 0};
  if (rank < 2 || rank > 3) {
    ok = false;
    return 0;
  }
  H5Sget_simple_extent_dims(space.get(), dims, nullptr);
  ok = rank == (cols == 0 ? 2 : 3) && dims[1] == rows && (cols == 0 || dims[2] == cols);
  return dims[0];
}

}  // namespace

template <class T>
static std::vector<T> read_whole_series(const Hdf5File& f, const std::string& name, hid_t mem_type,
                                        std::size_t rows, std::size_t cols, std::size_t& frames) {
  H5Id ds(H5Dopen2(f.id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds.valid()) throw Hdf5Error(f.path() + ": missing dataset " + name);
  bool ok = false;
  frames = static_cast<std::size_t>(series_frames(ds.get(), rows, cols, ok));
  if (!ok) throw Hdf5Error(f.path() + ": dataset " + name + " has the wrong shape");
  std::vector<T> v(frames * rows * (cols == 0 ? 1 : cols));
  if (!v.empty() && H5Dread(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    throw Hdf5Error(f.path() + ": dataset " + name + " cannot be read (corrupt data?)");
  return v;
}

std::vector<double> Hdf5File::read_series_doubles(const std::string& name, std::size_t rows,
                                                  std::size_t cols, std::size_t& frames) const {
  return read_whole_series<double>(*this, name, H5T_NATIVE_DOUBLE, rows, cols, frames);
}

std::vector<std::uint64_t> Hdf5File::read_series_u64(const std::string& name,
                                                     std::size_t& frames) const {
  return read_whole_series<std::uint64_t>(*this, name, H5T_NATIVE_UINT64, 1, 0, frames);
}

}  // namespace shearcell
