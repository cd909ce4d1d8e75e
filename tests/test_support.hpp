#pragma once
// Shared helpers for the tests: temporary directories, files, captured output.
#include <fcntl.h>
#include <spawn.h>
#include <stdlib.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "cli.hpp"
#include "hdf5_file.hpp"

extern char** environ;

namespace shearcell::test {

// Start BIN ARGS... as a process of its own, its output to /dev/null; returns its pid.
inline pid_t spawn(const std::vector<std::string>& args, std::string bin = SHEARCELL_BINARY) {
  std::vector<char*> argv;
  argv.push_back(bin.data());
  std::vector<std::string> copy = args;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  REQUIRE(posix_spawn(&pid, bin.c_str(), &actions, nullptr, argv.data(), environ) == 0);
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

inline std::string source_path(const std::string& rel) {
  return std::string(SHEARCELL_SOURCE_DIR) + "/" + rel;
}

class TempDir {
 public:
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "shearcell-test-XXXXXX").string();
    path_ = mkdtemp(tmpl.data());
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct CliResult {
  int status;
  std::string out, err;
};

// Run the command line in-process, capturing what it prints.
// Read a PNG's width and height from its header.
inline std::pair<unsigned, unsigned> png_size(const std::string& path) {
  const std::string b = read_text(path);
  if (b.size() < 24 || b.compare(1, 3, "PNG") != 0) return {0, 0};
  const auto be = [&](std::size_t at) {
    return (unsigned(static_cast<unsigned char>(b[at])) << 24) |
           (unsigned(static_cast<unsigned char>(b[at + 1])) << 16) |
           (unsigned(static_cast<unsigned char>(b[at + 2])) << 8) |
           unsigned(static_cast<unsigned char>(b[at + 3]));
  };
  return {be(16), be(20)};
}

inline CliResult run_cli(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  auto* old_out = std::cout.rdbuf(out.rdbuf());
  auto* old_err = std::cerr.rdbuf(err.rdbuf());
  const int status = cli_main(args);
  std::cout.rdbuf(old_out);
  std::cerr.rdbuf(old_err);
  return {status, out.str(), err.str()};
}

// Value of a `key = value` line in a command's output ("" when absent).
inline std::string output_value(const std::string& out, const std::string& key) {
  std::istringstream in(out);
  std::string line;
  std::string found;
  while (std::getline(in, line))
    if (line.rfind(key + " = ", 0) == 0) found = line.substr(key.size() + 3);
  return found;
}

// Change one double of a dataset in place; HDF5 recomputes the chunk's checksums, so only
// shearcell's own state hash can find it.
inline void rewrite_double(const std::string& file, const std::string& dataset, std::size_t index,
                           double factor) {
  Hdf5File f = Hdf5File::open_write(file);
  const hid_t ds = H5Dopen2(f.id(), dataset.c_str(), H5P_DEFAULT);
  REQUIRE(ds >= 0);
  const hid_t space = H5Dget_space(ds);
  std::vector<double> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
  REQUIRE(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) >= 0);
  REQUIRE(index < v.size());
  v[index] = v[index] * factor + 1e-9;
  REQUIRE(H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) >= 0);
  H5Sclose(space);
  H5Dclose(ds);
  f.close();
}

}  // namespace shearcell::test
