find_package(PkgConfig REQUIRED)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)

add_library(shearcell_io
  checkpoint.cpp
  config.cpp
  engine_tuning.cpp
  event_log.cpp
  frames.cpp
  hdf5_file.cpp
  json.cpp
  particles_csv.cpp
  scene_setup.cpp
  sweep_file.cpp
  zstd_filter.cpp
)
target_include_directories(shearcell_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shearcell_io PUBLIC shearcell_core PkgConfig::HDF5
                      PRIVATE tomlplusplus::tomlplusplus PkgConfig::XXHASH PkgConfig::ZSTD)

# The same zstd filter as an HDF5 plugin, for h5dump and h5py: HDF5_PLUGIN_PATH=build/plugins
add_library(h5zstd MODULE zstd_filter.cpp)
target_link_libraries(h5zstd PRIVATE PkgConfig::HDF5 PkgConfig::ZSTD)
set_target_properties(h5zstd PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/plugins
                      CXX_VISIBILITY_PRESET default)
add_dependencies(shearcell_io build_commit)
