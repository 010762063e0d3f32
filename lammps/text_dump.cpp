// LAMMPS text dumps of style custom ("ITEM: ATOMS id type radius x y vx vy
// ..."), read through zlib so that a .gz dump (dump custom/gz, or gzip
// afterwards) and a plain one read alike.
#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <numeric>
#include <sstream>

#include "lammps/dump.h"
#include "lammps/error.h"

namespace shakebox::lammps {

namespace {

class TextDump final : public DumpReader {
 public:
  explicit TextDump(const std::string& path) : path_(path) {
    file_ = gzopen(path.c_str(), "rb");
    if (file_ == nullptr) throw Error(path + ": cannot read the LAMMPS dump");
    gzbuffer(file_, 1 << 17);
  }
  ~TextDump() override {
    if (file_ != nullptr) gzclose(file_);
  }
  TextDump(const TextDump&) = delete;
  TextDump& operator=(const TextDump&) = delete;

  bool next(Snapshot& out) override;
  bool cutShort() const override { return cut_short_; }
  const std::string& path() const override { return path_; }

 private:
  // One line without its newline; false at the end of the file (or of
  // what gzip could decompress: a compressed file cut short ends there).
  bool readLine(std::string& line) {
    line.clear();
    char buffer[4096];
    for (;;) {
      if (gzgets(file_, buffer, sizeof buffer) == nullptr) return !line.empty() && complete_;
      line += buffer;
      if (!line.empty() && line.back() == '\n') {
        line.pop_back();
        if (!line.empty() && line.back() == '\r') line.pop_back();
        ++line_no_;
        complete_ = true;
        return true;
      }
      complete_ = false;  // a line without its newline at the end: cut short
    }
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw Error(path_ + ":" + std::to_string(line_no_) + ": " + what);
  }
  bool readSnapshot(Snapshot& out);

  std::string path_;
  gzFile file_ = nullptr;
  std::size_t line_no_ = 0;
  bool complete_ = true;
  bool cut_short_ = false;
  std::int64_t last_step_ = -1;
  std::size_t atoms_ = 0;
  bool first_ = true;
};

bool startsWith(const std::string& s, const char* prefix) {
  return s.rfind(prefix, 0) == 0;
}

struct Columns {
  int id = -1, type = -1, radius = -1, mass = -1, x = -1, y = -1, vx = -1, vy = -1, omega = -1;
  std::size_t count = 0;
};

Columns columnsOf(const std::string& header, const std::string& path, std::size_t line) {
  std::istringstream in(header.substr(std::strlen("ITEM: ATOMS")));
  Columns c;
  std::vector<std::string> names;
  for (std::string name; in >> name;) names.push_back(name);
  c.count = names.size();
  for (std::size_t k = 0; k < names.size(); ++k) {
    const std::string& n = names[k];
    const int at = static_cast<int>(k);
    if (n == "id")
      c.id = at;
    else if (n == "type")
      c.type = at;
    else if (n == "radius")
      c.radius = at;
    else if (n == "mass")
      c.mass = at;
    else if (n == "x" || n == "xu")
      c.x = at;
    else if (n == "y" || n == "yu")
      c.y = at;
    else if (n == "vx")
      c.vx = at;
    else if (n == "vy")
      c.vy = at;
    else if (n == "omegaz")
      c.omega = at;
    else if (n == "xs" || n == "ys" || n == "xsu" || n == "ysu")
      throw Error(path + ":" + std::to_string(line) + ": scaled coordinates (" + n +
                  ") are not read: dump x y (or xu yu)");
  }
  std::string missing;
  const std::pair<int, const char*> needed[] = {
      {c.id, "id"}, {c.type, "type"}, {c.radius, "radius"}, {c.x, "x"},
      {c.y, "y"},   {c.vx, "vx"},     {c.vy, "vy"}};
  for (const auto& [at, name] : needed)
    if (at < 0) missing += std::string(missing.empty() ? "" : ", ") + name;
  if (!missing.empty())
    throw Error(path + ":" + std::to_string(line) + ": the dump lacks column(s) " + missing +
                " (shakebox reads dump custom with id type radius x y vx vy; mass and omegaz "
                "are read when there)");
  return c;
}

bool TextDump::next(Snapshot& out) {
  if (cut_short_) return false;
  return readSnapshot(out);
}

bool TextDump::readSnapshot(Snapshot& out) {
  std::string line;
  out = Snapshot{};
  bool have_step = false;
  std::size_t atoms = 0;
  bool have_atoms_count = false;
  for (;;) {
    if (!readLine(line)) {
      // The end: clean between snapshots, cut short inside one.
      if (have_step || !complete_) cut_short_ = true;
      return false;
    }
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    if (!startsWith(line, "ITEM:")) {
      if (first_) fail("not a LAMMPS text dump (expected \"ITEM: TIMESTEP\")");
      fail("unexpected line outside an ITEM block: \"" + line.substr(0, 60) + "\"");
    }
    std::string value;
    if (startsWith(line, "ITEM: TIMESTEP")) {
      if (!readLine(value)) return cut_short_ = true, false;
      char* end = nullptr;
      out.step = std::strtoll(value.c_str(), &end, 10);
      if (end == value.c_str()) fail("a timestep that is not an integer: \"" + value + "\"");
      if (out.step <= last_step_)
        fail("timestep " + std::to_string(out.step) + " after " + std::to_string(last_step_) +
             ": the steps must grow (two runs appended to one dump?)");
      have_step = true;
    } else if (startsWith(line, "ITEM: TIME")) {
      if (!readLine(value)) return cut_short_ = true, false;
      out.time_s = std::strtod(value.c_str(), nullptr);
    } else if (startsWith(line, "ITEM: NUMBER OF ATOMS")) {
      if (!readLine(value)) return cut_short_ = true, false;
      const long long n = std::strtoll(value.c_str(), nullptr, 10);
      if (n < 0 || n > (1LL << 28)) fail("implausible atom count \"" + value + "\"");
      atoms = static_cast<std::size_t>(n);
      have_atoms_count = true;
    } else if (startsWith(line, "ITEM: BOX BOUNDS")) {
      for (int k = 0; k < 3; ++k)
        if (!readLine(value)) return cut_short_ = true, false;
    } else if (startsWith(line, "ITEM: ATOMS")) {
      if (!have_step || !have_atoms_count)
        fail("an ATOMS block without its TIMESTEP and NUMBER OF ATOMS");
      const Columns c = columnsOf(line, path_, line_no_);
      if (!first_ && atoms != atoms_)
        fail("the snapshot at step " + std::to_string(out.step) + " has " + std::to_string(atoms) +
             " atoms, the first had " + std::to_string(atoms_));
      std::vector<double> rows(atoms * c.count);
      for (std::size_t a = 0; a < atoms; ++a) {
        if (!readLine(value)) return cut_short_ = true, false;
        const char* p = value.c_str();
        for (std::size_t k = 0; k < c.count; ++k) {
          char* end = nullptr;
          rows[a * c.count + k] = std::strtod(p, &end);
          if (end == p) {
            // The last row of a killed run may stop mid-line.
            if (!complete_) return cut_short_ = true, false;
            fail("atom row " + std::to_string(a + 1) + " has fewer than " +
                 std::to_string(c.count) + " numbers");
          }
          p = end;
        }
      }
      if (!complete_) return cut_short_ = true, false;
      // Rows in id order (a dump without "sort id" lists them by processor).
      std::vector<std::size_t> order(atoms);
      std::iota(order.begin(), order.end(), 0);
      auto col = [&](std::size_t row, int k) { return rows[row * c.count + k]; };
      std::sort(order.begin(), order.end(),
                [&](std::size_t a, std::size_t b) { return col(a, c.id) < col(b, c.id); });
      for (std::size_t r : order) {
        out.id.push_back(static_cast<std::int64_t>(col(r, c.id)));
        out.type.push_back(static_cast<std::int32_t>(col(r, c.type)));
        out.radius_cm.push_back(col(r, c.radius));
        if (c.mass >= 0) out.mass_g.push_back(col(r, c.mass));
        out.position_cm.insert(out.position_cm.end(), {col(r, c.x), col(r, c.y)});
        out.velocity_cm_per_s.insert(out.velocity_cm_per_s.end(), {col(r, c.vx), col(r, c.vy)});
        if (c.omega >= 0) out.omega_rad_per_s.push_back(col(r, c.omega));
      }
      for (std::size_t k = 1; k < out.id.size(); ++k)
        if (out.id[k] == out.id[k - 1])
          fail("atom id " + std::to_string(out.id[k]) + " appears twice in the snapshot at step " +
               std::to_string(out.step));
      first_ = false;
      atoms_ = atoms;
      last_step_ = out.step;
      return true;
    }
    // Other ITEMs (UNITS, ...) carry one value line.
    else if (!readLine(value)) {
      return cut_short_ = true, false;
    }
  }
}

}  // namespace

std::unique_ptr<DumpReader> openTextDump(const std::string& path) {
  return std::make_unique<TextDump>(path);
}

}  // namespace shakebox::lammps
