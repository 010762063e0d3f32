// Explicit initial particles from CSV (core/initial_csv.h).
#include "core/initial_csv.h"

#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <string_view>

#include "files/error.h"

namespace shakebox {
namespace {

constexpr std::array<std::string_view, 7> kColumns = {
    "x_cm", "y_cm", "vx_cm_per_s", "vy_cm_per_s", "omega_rad_per_s", "radius_cm", "kind"};
constexpr std::size_t kKindColumn = 6;
constexpr std::size_t kRadiusColumn = 5;
// A row is seven numbers and a word: far shorter than this.
constexpr std::size_t kMaxLineBytes = 4096;
constexpr std::uint64_t kMaxCsvBytes = std::uint64_t{4} << 30;
// More particles than any run holds (grains.count is at most 10^7).
constexpr std::size_t kMaxRows = 20'000'000;

std::string columnList() {
  std::string s;
  for (const std::string_view c : kColumns) {
    if (!s.empty()) s += ',';
    s += c;
  }
  return s;
}

std::string_view trim(std::string_view s) {
  const auto space = [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; };
  while (!s.empty() && space(s.front())) s.remove_prefix(1);
  while (!s.empty() && space(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> splitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  while (true) {
    const std::size_t comma = line.find(',');
    fields.push_back(trim(line.substr(0, comma)));
    if (comma == std::string_view::npos) break;
    line.remove_prefix(comma + 1);
  }
  return fields;
}

class RowParser {
 public:
  RowParser(const std::string& path, std::size_t line) : path_(path), line_(line) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw ConfigError(path_ + ":" + std::to_string(line_) + ": " + what);
  }
  [[noreturn]] void failColumn(std::size_t column, std::string_view value,
                               const std::string& why) const {
    fail("column '" + std::string(kColumns[column]) + "' = '" + std::string(value) + "' " + why);
  }

  // A finite double, the whole field (a leading '+' allowed).
  double number(std::size_t column, std::string_view text) const {
    std::string_view digits = text;
    if (digits.size() > 1 && digits.front() == '+' && digits[1] != '-') digits.remove_prefix(1);
    double v = 0;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
    if (text.empty() || ec == std::errc::invalid_argument || end != digits.data() + digits.size()) {
      failColumn(column, text, "is not a number");
    }
    if (ec == std::errc::result_out_of_range) {
      failColumn(column, text, "is not representable as a double");
    }
    if (!std::isfinite(v)) failColumn(column, text, "is not finite");
    return v;
  }

  traj::Species kind(std::string_view text) const {
    if (text == "grain") return traj::Species::Grain;
    if (text == "intruder") return traj::Species::Intruder;
    if (text == "wall") return traj::Species::Wall;
    failColumn(kKindColumn, text, "is not a kind: expected grain, intruder or wall");
  }

 private:
  const std::string& path_;
  std::size_t line_;
};

}  // namespace

namespace {

InitialParticles readRows(files::InputFile& in, const std::string& path) {
  InitialParticles p;
  std::string text;
  std::size_t line_no = 0;
  while (in.getline(text, kMaxLineBytes)) {
    ++line_no;
    std::string_view line = text;
    if (line_no == 1 && line.substr(0, 3) == "\xEF\xBB\xBF") line.remove_prefix(3);  // UTF-8 BOM
    line = trim(line);  // also drops the '\r' of CRLF line ends
    if (line.empty() || line.front() == '#') continue;

    const RowParser row(path, line_no);
    const std::vector<std::string_view> fields = splitFields(line);
    if (line.substr(0, 4) == "x_cm") {
      for (std::size_t i = 0; i < kColumns.size(); ++i) {
        const std::string_view got = i < fields.size() ? fields[i] : std::string_view("(none)");
        if (got != kColumns[i]) {
          row.fail("header column " + std::to_string(i + 1) + " is '" + std::string(got) +
                   "', expected '" + std::string(kColumns[i]) + "' (header: " + columnList() + ")");
        }
      }
      if (fields.size() != kColumns.size()) {
        row.fail("header has " + std::to_string(fields.size()) + " columns, expected " +
                 std::to_string(kColumns.size()) + " (" + columnList() + ")");
      }
      continue;
    }
    if (fields.size() != kColumns.size()) {
      row.fail("expected " + std::to_string(kColumns.size()) + " columns (" + columnList() +
               "), got " + std::to_string(fields.size()));
    }
    std::array<double, kKindColumn> v{};
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = row.number(i, fields[i]);
    if (!(v[kRadiusColumn] > 0))
      row.failColumn(kRadiusColumn, fields[kRadiusColumn], "must be > 0");
    p.x_cm.push_back(v[0]);
    p.y_cm.push_back(v[1]);
    p.vx_cm_per_s.push_back(v[2]);
    p.vy_cm_per_s.push_back(v[3]);
    p.omega_rad_per_s.push_back(v[4]);
    p.radius_cm.push_back(v[kRadiusColumn]);
    p.kind.push_back(row.kind(fields[kKindColumn]));
    p.line.push_back(line_no);
    if (p.size() > kMaxRows)
      row.fail("more than " + std::to_string(kMaxRows) +
               " particle rows: more than any run holds (grains.count is at most 10000000)");
  }
  if (p.size() == 0) throw ConfigError(path + ": no particle rows (expected " + columnList() + ")");
  return p;
}

}  // namespace

InitialParticles loadInitialCsv(const std::string& path, const files::InputOptions& options) {
  std::error_code fs_error;
  if (std::filesystem::is_directory(path, fs_error)) {
    throw ConfigError(path + ": is a directory, not an initial-particles CSV file");
  }
  try {
    files::InputFile in(path, "initial-particles CSV", kMaxCsvBytes, options);
    return readRows(in, path);
  } catch (const files::Error& e) {
    throw ConfigError(e.what());
  }
}

}  // namespace shakebox
