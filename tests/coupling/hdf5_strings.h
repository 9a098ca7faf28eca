#pragma once
// Counts the strings of an HDF5 file, datasets and attributes of every
// object, by length kind: what test_checkpoint and test_snapshots check of
// the files cemdem writes (fixed-length strings only, so that the file has no
// global heap: snapshot/hdf5_detail.h, fixed_string_type).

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
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0)
    return c;
  H5Ovisit(
      f, H5_INDEX_NAME, H5_ITER_NATIVE,
      [](hid_t root, const char* name, const H5O_info_t* info, void* data) -> herr_t {
        auto& count = *static_cast<StringCount*>(data);
        const hid_t obj = H5Oopen(root, name, H5P_DEFAULT);
        if (obj < 0)
          return -1;
        if (info->type == H5O_TYPE_DATASET) {
          const hid_t t = H5Dget_type(obj);
          count.add(t);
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
            data);
        H5Oclose(obj);
        return 0;
      },
      &c);
  H5Fclose(f);
  return c;
}

} // namespace cemdem::test
