#include "files/identity.h"

#include <sys/stat.h>

#include <filesystem>

#include "files/error.h"

namespace shakebox::files {

namespace fs = std::filesystem;

bool FileKey::operator==(const FileKey& o) const {
  return exists == o.exists && device == o.device && inode == o.inode && name == o.name;
}

namespace {

// The folder's identity and the name: where a file is or would be made.
FileKey placeOf(const std::string& path) {
  FileKey key;
  struct stat st {};
  // A symlink is followed to the file that writing it would create.
  fs::path p(path);
  std::error_code ec;
  for (int hops = 0; hops < 40 && fs::is_symlink(fs::symlink_status(p, ec)); ++hops) {
    const fs::path target = fs::read_symlink(p, ec);
    if (ec) break;
    p = target.is_absolute() ? target : p.parent_path() / target;
  }
  const fs::path folder = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  if (::stat(folder.c_str(), &st) == 0) {
    key.device = st.st_dev;
    key.inode = st.st_ino;
    key.name = p.filename().string();
  } else {
    // No folder either: nothing can be written there; compare spellings.
    key.name = fs::absolute(p, ec).lexically_normal().string();
  }
  return key;
}

}  // namespace

FileKey keyOf(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    FileKey key;
    key.exists = true;
    key.device = st.st_dev;
    key.inode = st.st_ino;
    return key;
  }
  return placeOf(path);  // not there (yet)
}

bool sameFile(const std::string& a, const std::string& b) {
  return keyOf(a) == keyOf(b);
}

bool samePlace(const std::string& a, const std::string& b) {
  return sameFile(a, b) || placeOf(a) == placeOf(b);
}

namespace {

std::string describe(const RolePath& p) {
  return p.role + " " + p.path;
}

// "is the same file as" where the spellings differ, "is" where they agree.
std::string sameAs(const RolePath& a, const RolePath& b) {
  return a.path == b.path ? " is also " + b.role : " is the same file as " + describe(b);
}

}  // namespace

void refuseOverlaps(const std::vector<RolePath>& inputs, const std::vector<RolePath>& outputs) {
  std::vector<FileKey> input_keys, output_keys;
  for (const RolePath& in : inputs) input_keys.push_back(keyOf(in.path));
  for (const RolePath& out : outputs) output_keys.push_back(keyOf(out.path));
  for (std::size_t o = 0; o < outputs.size(); ++o) {
    if (outputs[o].path.empty()) continue;
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      if (inputs[i].path.empty() || !(output_keys[o] == input_keys[i])) continue;
      throw Error(describe(outputs[o]) + sameAs(outputs[o], inputs[i]) +
                  ": writing it would destroy an input; choose another output");
    }
    for (std::size_t k = 0; k < o; ++k) {
      if (outputs[k].path.empty() || !(output_keys[o] == output_keys[k])) continue;
      throw Error(describe(outputs[o]) + sameAs(outputs[o], outputs[k]) +
                  ": one would overwrite the other; choose another output name");
    }
  }
}

}  // namespace shakebox::files
