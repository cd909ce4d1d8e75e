#pragma once
// A thin RAII layer over the HDF5 C API: files, groups, typed datasets (compressed with
// shuffle + zstd), attributes. Every failure throws Hdf5Error naming the file and object.

#include <hdf5.h>

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace shearcell {

class Hdf5Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class H5Id {
 public:
  H5Id() = default;
  H5Id(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  H5Id(H5Id&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  H5Id& operator=(H5Id&& o) noexcept;
  H5Id(const H5Id&) = delete;
  H5Id& operator=(const H5Id&) = delete;
  ~H5Id() { reset(); }
  void reset();
  hid_t release() {  // give up ownership without closing
    const hid_t id = id_;
    id_ = -1;
    return id;
  }
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

class Hdf5File {
 public:
  static Hdf5File create(const std::string& path);  // truncates
  static Hdf5File open_read(const std::string& path);
  static Hdf5File open_write(const std::string& path);
  void close();
  const std::string& path() const { return path_; }
  hid_t id() const { return file_.get(); }

  void create_group(const std::string& name);
  bool exists(const std::string& name) const;

  // Datasets of N x cols (cols = 0: a 1-D array of N), little-endian, chunked whole,
  // shuffle + zstd.
  void write(const std::string& name, std::span<const double> v, std::size_t cols = 0);
  void write(const std::string& name, const std::vector<std::uint8_t>& v);
  void write_text(const std::string& name, const std::string& text);  // 1-D uint8, compressed
  std::vector<double> read_doubles(const std::string& name, std::size_t expect_rows,
                                   std::size_t cols = 0) const;
  std::vector<std::uint8_t> read_bytes(const std::string& name) const;
  std::string read_text(const std::string& name) const;

  // Attributes on an object ("/" for the file).
  void attr(const std::string& obj, const std::string& name, const std::string& value);
  void attr(const std::string& obj, const std::string& name, std::uint64_t value);
  void attr(const std::string& obj, const std::string& name, double value);
  std::string attr_string(const std::string& obj, const std::string& name) const;
  std::uint64_t attr_u64(const std::string& obj, const std::string& name) const;
  double attr_double(const std::string& obj, const std::string& name) const;

  // Extendible frame datasets: [frames, rows, cols], one chunk per frame.
  void create_series(const std::string& name, hid_t type, std::size_t rows, std::size_t cols);
  void append(const std::string& name, hid_t mem_type, const void* data, std::size_t rows,
              std::size_t cols);
  // A whole frame dataset [frames, rows(, cols)]; `frames` receives the frame count.
  std::vector<double> read_series_doubles(const std::string& name, std::size_t rows,
                                          std::size_t cols, std::size_t& frames) const;
  std::vector<std::uint64_t> read_series_u64(const std::string& name, std::size_t& frames) const;

 private:
  static Hdf5File open(const std::string& path, unsigned flags, const char* failure);
  [[noreturn]] void fail(const std::string& what) const;
  void write_scalar_attr(const std::string& obj, const std::string& name, hid_t file_type,
                         hid_t mem_type, const void* value);
  void read_scalar_attr(const std::string& obj, const std::string& name, hid_t mem_type,
                        void* value) const;
  std::string path_;
  H5Id file_;
};

// Turn off HDF5's own error printing (we report errors ourselves) and register zstd.
void init_hdf5();

}  // namespace shearcell
