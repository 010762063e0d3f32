#include <hdf5.h>
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <string>

#include "lammps/dump.h"
#include "traj/hdf5_util.h"

namespace shakebox::lammps {

using traj::h5::Handle;

Format detectFormat(const std::string& path) {
  gzFile file = gzopen(path.c_str(), "rb");
  if (file == nullptr) return Format::NotLammps;
  char head[8] = {};
  const int got = gzread(file, head, sizeof head);
  const bool compressed = gzdirect(file) == 0;
  gzclose(file);
  if (got >= 5 && std::string(head, 5) == "ITEM:") return Format::TextDump;
  static const char kHdf5[8] = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};
  if (compressed || got < 8 || !std::equal(head, head + 8, kHdf5)) return Format::NotLammps;
  traj::h5::QuietErrors quiet;
  Handle h5(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!h5.valid() || !traj::h5::exists(h5.get(), "/h5md/creator")) return Format::NotLammps;
  Handle creator(H5Gopen2(h5.get(), "/h5md/creator", H5P_DEFAULT));
  std::string name = traj::h5::readStringAttribute(creator.get(), "name");
  std::transform(name.begin(), name.end(), name.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  return name == "lammps" ? Format::H5md : Format::NotLammps;
}

}  // namespace shakebox::lammps
