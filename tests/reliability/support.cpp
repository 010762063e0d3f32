#include "tests/reliability/support.h"

#include <hdf5.h>

#include <vector>

namespace shakebox::reliability {

namespace {

std::vector<std::string> datasetsUnder(hid_t file, const char* root) {
  std::vector<std::string> names;
  if (H5Lexists(file, root, H5P_DEFAULT) <= 0) return names;
  hid_t group = H5Gopen2(file, root, H5P_DEFAULT);
  H5Ovisit(
      group, H5_INDEX_NAME, H5_ITER_INC,
      [](hid_t, const char* name, const H5O_info_t* info, void* data) -> herr_t {
        if (info->type == H5O_TYPE_DATASET)
          static_cast<std::vector<std::string>*>(data)->push_back(name);
        return 0;
      },
      &names);
  H5Gclose(group);
  for (std::string& n : names) n = std::string(root) + "/" + n;
  return names;
}

std::string bytesOf(hid_t file, const std::string& name, std::vector<hsize_t>& dims,
                    std::string& type_text) {
  hid_t set = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  hid_t space = H5Dget_space(set);
  const int rank = H5Sget_simple_extent_ndims(space);
  dims.assign(static_cast<std::size_t>(rank > 0 ? rank : 0), 0);
  if (rank > 0) H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  hid_t type = H5Dget_type(set);
  hid_t native = H5Tget_native_type(type, H5T_DIR_ASCEND);
  type_text = std::to_string(H5Tget_class(type)) + "/" + std::to_string(H5Tget_size(type));
  const auto points = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space));
  std::string bytes(points * H5Tget_size(native), '\0');
  if (points > 0 && H5Dread(set, native, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data()) < 0)
    bytes = "<unreadable>";
  H5Tclose(native);
  H5Tclose(type);
  H5Sclose(space);
  H5Dclose(set);
  return bytes;
}

}  // namespace

std::string compareTrajectories(const std::string& a_path, const std::string& b_path) {
  hid_t a = H5Fopen(a_path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  hid_t b = H5Fopen(b_path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  std::string difference;
  if (a < 0 || b < 0) difference = "cannot open " + (a < 0 ? a_path : b_path);
  std::size_t compared = 0;
  for (const char* root : {"/particles", "/observables"}) {
    if (!difference.empty()) break;
    const auto na = datasetsUnder(a, root), nb = datasetsUnder(b, root);
    if (na != nb) {
      difference = std::string("the datasets under ") + root + " differ";
      break;
    }
    for (const std::string& name : na) {
      std::vector<hsize_t> da, db;
      std::string ta, tb;
      const std::string va = bytesOf(a, name, da, ta), vb = bytesOf(b, name, db, tb);
      ++compared;
      if (da != db || ta != tb || va != vb) {
        difference = name + " differs";
        break;
      }
    }
  }
  if (difference.empty() && compared < 20)
    difference = "only " + std::to_string(compared) + " datasets to compare";
  if (a >= 0) H5Fclose(a);
  if (b >= 0) H5Fclose(b);
  return difference;
}

}  // namespace shakebox::reliability
