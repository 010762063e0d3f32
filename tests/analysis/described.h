#pragma once
// Every dataset of an HDF5 file, and those without a "description".
#include <hdf5.h>

#include <string>
#include <vector>

namespace shakebox::analysis::testing {

inline std::vector<std::string> datasetsWithoutDescription(const std::string& path,
                                                           std::size_t* datasets = nullptr) {
  struct Visit {
    std::vector<std::string> missing;
    std::size_t seen = 0;
  } visit;
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) return {"<cannot open " + path + ">"};
  H5Ovisit(
      file, H5_INDEX_NAME, H5_ITER_NATIVE,
      [](hid_t root, const char* name, const H5O_info_t* info, void* data) -> herr_t {
        auto& v = *static_cast<Visit*>(data);
        if (info->type != H5O_TYPE_DATASET) return 0;
        ++v.seen;
        if (H5Aexists_by_name(root, name, "description", H5P_DEFAULT) <= 0)
          v.missing.push_back(std::string("/") + name);
        return 0;
      },
      &visit);
  H5Fclose(file);
  if (datasets != nullptr) *datasets = visit.seen;
  return visit.missing;
}

}  // namespace shakebox::analysis::testing
