#include "zstd_filter.hpp"

#include <H5PLextern.h>
#include <hdf5.h>
#include <zstd.h>

#include <cstdlib>

namespace shearcell {
namespace {

// HDF5 filter callback: compress (or, with H5Z_FLAG_REVERSE, decompress) *buf in place.
// Returns the new data size, 0 on failure (HDF5 then reports the chunk as unreadable).
size_t zstd_filter(unsigned flags, size_t cd_nelmts, const unsigned cd_values[], size_t nbytes,
                   size_t* buf_size, void** buf) {
  if (flags & H5Z_FLAG_REVERSE) {
    const unsigned long long size = ZSTD_getFrameContentSize(*buf, nbytes);
    if (size == ZSTD_CONTENTSIZE_ERROR || size == ZSTD_CONTENTSIZE_UNKNOWN) return 0;
    void* out = std::malloc(size == 0 ? 1 : size);
    if (!out) return 0;
    const size_t got = ZSTD_decompress(out, size, *buf, nbytes);
    if (ZSTD_isError(got) || got != size) {
      std::free(out);
      return 0;
    }
    std::free(*buf);
    *buf = out;
    *buf_size = size;
    return got;
  }
  const int level = cd_nelmts > 0 ? static_cast<int>(cd_values[0]) : 3;
  const size_t bound = ZSTD_compressBound(nbytes);
  void* out = std::malloc(bound);
  if (!out) return 0;
  // With the frame checksum, a damaged chunk fails to decompress instead of decoding to
  // different numbers.
  ZSTD_CCtx* cctx = ZSTD_createCCtx();
  ZSTD_CCtx_setParameter(cctx, ZSTD_c_compressionLevel, level);
  ZSTD_CCtx_setParameter(cctx, ZSTD_c_checksumFlag, 1);
  const size_t got = ZSTD_compress2(cctx, out, bound, *buf, nbytes);
  ZSTD_freeCCtx(cctx);
  if (ZSTD_isError(got)) {
    std::free(out);
    return 0;
  }
  std::free(*buf);
  *buf = out;
  *buf_size = bound;
  return got;
}

const H5Z_class2_t kZstdClass = {
    H5Z_CLASS_T_VERS, kZstdFilterId, 1,           1, "zstd (shearcell, libzstd)",
    nullptr,          nullptr,       zstd_filter,
};

}  // namespace

const H5Z_class2_t* zstd_filter_class() {
  return &kZstdClass;
}

void register_zstd_filter() {
  static const bool done = [] { return H5Zregister(&kZstdClass) >= 0; }();
  (void)done;
}

}  // namespace shearcell

// Entry points of the HDF5 plugin interface (used only in libh5zstd.so).
extern "C" {
H5PL_type_t H5PLget_plugin_type(void) {
  return H5PL_TYPE_FILTER;
}
const void* H5PLget_plugin_info(void) {
  return shearcell::zstd_filter_class();
}
}
