#pragma once
// An output written beside its final name and renamed onto it when
// complete: a file already there is replaced only by a finished one, and a
// command that fails or is killed leaves it as it was.
#include <string>

namespace shakebox::files {

class Replacement {
 public:
  explicit Replacement(std::string final_path);
  ~Replacement();  // removes the partial file unless committed
  Replacement(const Replacement&) = delete;
  Replacement& operator=(const Replacement&) = delete;

  // Where to write: `<final>.partial`.
  const std::string& path() const { return partial_; }
  const std::string& finalPath() const { return final_; }
  // Syncs the written file and renames it onto the final name. Throws Error.
  void commit();

 private:
  std::string final_, partial_;
  bool committed_ = false;
};

std::string partialPath(const std::string& final_path);

}  // namespace shakebox::files
