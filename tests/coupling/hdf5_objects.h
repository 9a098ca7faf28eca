#pragma once
// Every object of an HDF5 file, opened, for the tests that look at what the
// files cemdem writes hold (hdf5_strings.h, hdf5_chunks.h).

#include <hdf5.h>

#include <filesystem>
#include <functional>

namespace cemdem::test {

// Calls `f(object, type)` for every group, dataset and named type of `file`;
// nothing when the file does not open.
inline void for_each_object(const std::filesystem::path& file,
                            const std::function<void(hid_t, H5O_type_t)>& f) {
  const hid_t h = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (h < 0)
    return;
  H5Ovisit(
      h, H5_INDEX_NAME, H5_ITER_NATIVE,
      [](hid_t root, const char* name, const H5O_info_t* info, void* data) -> herr_t {
        const hid_t obj = H5Oopen(root, name, H5P_DEFAULT);
        if (obj < 0)
          return -1;
        (*static_cast<const std::function<void(hid_t, H5O_type_t)>*>(data))(obj, info->type);
        H5Oclose(obj);
        return 0;
      },
      const_cast<std::function<void(hid_t, H5O_type_t)>*>(&f));
  H5Fclose(h);
}

} // namespace cemdem::test
