#pragma once
// Counts the strings of an HDF5 file, datasets and attributes of every
// object, by length kind: what test_checkpoint and test_snapshots check of
// the files cemdem writes (fixed-length strings only, so that the file has no
// global heap: snapshot/hdf5_detail.h, fixed_string_type).

#include "hdf5_objects.h"

#include <hdf5.h>

#include <filesystem>

namespace cemdem::test {

struct StringCount {
  int fixed = 0, variable = 0;

  void add(hid_t type) {
    if (H5Tget_class(type) != H5T_STRING)
      return;
    (H5Tis_variable_str(type) > 0 ? variable : fixed) += 1;
  }
};

inline StringCount count_strings(const std::filesystem::path& file) {
  StringCount c;
  for_each_object(file, [&](hid_t obj, H5O_type_t type) {
    if (type == H5O_TYPE_DATASET) {
      const hid_t t = H5Dget_type(obj);
      c.add(t);
      H5Tclose(t);
    }
    hsize_t idx = 0;
    H5Aiterate2(
        obj, H5_INDEX_NAME, H5_ITER_INC, &idx,
        [](hid_t o, const char* attribute, const H5A_info_t*, void* d) -> herr_t {
          const hid_t a = H5Aopen(o, attribute, H5P_DEFAULT);
          const hid_t t = H5Aget_type(a);
          static_cast<StringCount*>(d)->add(t);
          H5Tclose(t);
          H5Aclose(a);
          return 0;
        },
        &c);
  });
  return c;
}

} // namespace cemdem::test
