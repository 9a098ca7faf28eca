#pragma once
// The chunked datasets of an HDF5 file by how well libhdf5 can tell damage
// from data: whether their chunks carry a Fletcher-32 checksum (checked
// before a chunk is inflated) and whether their chunk index is the 1.8
// format's version-1 B-tree, which has none (a damaged one read a fuzzed
// checkpoint past libhdf5's buffers: tests/fuzz/hdf5_crashes). What
// test_checkpoint and test_snapshots check of the files cemdem writes.

#include "hdf5_objects.h"

#include <hdf5.h>

#include <filesystem>

namespace cemdem::test {

struct ChunkCount {
  int chunked = 0;      // datasets stored in chunks
  int checksummed = 0;  // of them, with the Fletcher-32 filter
  int btree1_index = 0; // of them, indexed by a version-1 B-tree (no checksum)
};

inline void count_dataset(hid_t ds, ChunkCount& c) {
  const hid_t dcpl = H5Dget_create_plist(ds);
  if (H5Pget_layout(dcpl) == H5D_CHUNKED) {
    ++c.chunked;
    for (int i = 0, n = H5Pget_nfilters(dcpl); i < n; ++i) {
      unsigned flags = 0;
      std::size_t nvalues = 0;
      if (H5Pget_filter2(dcpl, static_cast<unsigned>(i), &flags, &nvalues, nullptr, 0, nullptr,
                         nullptr) == H5Z_FILTER_FLETCHER32)
        ++c.checksummed;
    }
    H5D_chunk_index_t index{};
    if (H5Dget_chunk_index_type(ds, &index) >= 0 && index == H5D_CHUNK_IDX_BTREE)
      ++c.btree1_index;
  }
  H5Pclose(dcpl);
}

inline ChunkCount count_chunks(const std::filesystem::path& file) {
  ChunkCount c;
  for_each_object(file, [&](hid_t obj, H5O_type_t type) {
    if (type == H5O_TYPE_DATASET)
      count_dataset(obj, c);
  });
  return c;
}

} // namespace cemdem::test
