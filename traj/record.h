#pragma once
// A flat set of named arrays saved as one small HDF5 file: the engine's
// checkpoints. Saving writes a temporary file, syncs it and renames it over
// the target, so a file at the target path is always complete.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "traj/error.h"

namespace shakebox::traj {

class Record {
 public:
  void put(const std::string& name, std::vector<double> values);
  void put(const std::string& name, std::vector<std::int64_t> values);
  void put(const std::string& name, std::string text);
  void put(const std::string& name, double value) { put(name, std::vector<double>{value}); }
  void putInt(const std::string& name, std::int64_t value) {
    put(name, std::vector<std::int64_t>{value});
  }

  // Throw traj::Error naming the record's file and the entry when it is
  // missing or of another type (or, for the scalars, not of length one).
  const std::vector<double>& doubles(const std::string& name) const;
  const std::vector<std::int64_t>& ints(const std::string& name) const;
  const std::string& text(const std::string& name) const;
  double scalar(const std::string& name) const;
  std::int64_t integer(const std::string& name) const;
  bool has(const std::string& name) const;

  std::string source;  // the file it was read from, for messages

 private:
  friend void saveRecord(const std::string& path, const Record& record);
  std::map<std::string, std::vector<double>> doubles_;
  std::map<std::string, std::vector<std::int64_t>> ints_;
  std::map<std::string, std::string> texts_;
};

// CRC-32 (zlib) of some bytes, as records and checkpoints use it.
std::uint32_t checksum(const void* bytes, std::size_t size);

// Throws traj::Error naming the path when it cannot be written.
void saveRecord(const std::string& path, const Record& record);
// Throws traj::Error when the file is missing, not HDF5 or damaged.
Record loadRecord(const std::string& path);

}  // namespace shakebox::traj
