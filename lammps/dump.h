#pragma once
// LAMMPS output that `shakebox analyze` reads: text dumps of style custom
// (plain or gzip-compressed, by content, not by name) and files of `dump
// h5md`. Both are read one snapshot at a time, rows ordered by atom id.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace shakebox::lammps {

// One snapshot, per atom in ascending id order. Columns a dump lacks are
// empty (type, radius, mass, omega) or NaN-free as listed.
struct Snapshot {
  std::int64_t step = 0;
  std::optional<double> time_s;  // ITEM: TIME (dump_modify time yes) or h5md time
  std::vector<std::int64_t> id;
  std::vector<std::int32_t> type;  // LAMMPS atom type
  std::vector<double> radius_cm, mass_g;
  std::vector<double> position_cm;        // [N][2]
  std::vector<double> velocity_cm_per_s;  // [N][2]
  std::vector<double> omega_rad_per_s;    // omegaz
  std::size_t size() const { return id.size(); }
};

enum class Format { NotLammps, TextDump, H5md };
// A text dump starts with "ITEM:" (gzip or not); an HDF5 file whose
// /h5md/creator name is "lammps" is a dump h5md. Anything else (a shakebox
// trajectory, say) is NotLammps. Never throws.
Format detectFormat(const std::string& path);

// Reads snapshots in file order. Throws lammps::Error naming the file, the
// line (text) or dataset (h5md) and what is wrong: a missing column (id,
// type, x, y, vx, vy; radius for a text dump), a changing atom count, a
// step that does not grow.
class DumpReader {
 public:
  virtual ~DumpReader() = default;
  // The next complete snapshot; false at the end. A text dump whose last
  // snapshot is cut short (LAMMPS killed while writing it) ends before it,
  // with cutShort() set.
  virtual bool next(Snapshot& out) = 0;
  virtual bool cutShort() const = 0;
  virtual const std::string& path() const = 0;
};

std::unique_ptr<DumpReader> openTextDump(const std::string& path);
// `group`: the particles group of /particles; "" = the only one there.
std::unique_ptr<DumpReader> openH5mdDump(const std::string& path, const std::string& group = "");

}  // namespace shakebox::lammps
