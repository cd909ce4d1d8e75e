#pragma once
// The registered HDF5 Zstandard filter (id 32015, cd_values[0] = compression level),
// implemented on libzstd. Compiled into shearcell (registered in-process) and into the
// plugin library libh5zstd.so, so that h5dump and h5py read our files with
// HDF5_PLUGIN_PATH pointing at it.
#include <hdf5.h>

namespace shearcell {

inline constexpr H5Z_filter_t kZstdFilterId = 32015;

const H5Z_class2_t* zstd_filter_class();

// Register the filter with the HDF5 library of this process (idempotent).
void register_zstd_filter();

}  // namespace shearcell
