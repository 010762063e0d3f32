#pragma once
// Which file a path names, by identity rather than spelling: symlinks, hard
// links, "./x" and "x" all name one file. Commands compare their outputs
// (and the files derived from them: a sidecar, a checkpoint) with their
// inputs before they write anything.
#include <sys/types.h>

#include <string>
#include <vector>

namespace shakebox::files {

// An existing file: its device and inode. A path that does not exist yet:
// its folder's device and inode and its name (two such paths are one file
// once written when they agree).
struct FileKey {
  bool exists = false;
  dev_t device = 0;
  ino_t inode = 0;
  std::string name;  // only when !exists
  bool operator==(const FileKey& other) const;
};

FileKey keyOf(const std::string& path);
bool sameFile(const std::string& a, const std::string& b);
// The same file, or the same name in the same folder: for files that are
// replaced by renaming (a checkpoint), whose inode changes as they are
// rewritten.
bool samePlace(const std::string& a, const std::string& b);

// A path with what it is to the command, for messages: {"the config file",
// "keep.toml"}, {"-o", "traj.h5"}, {"the ParaView sidecar", "traj.xmf"}.
struct RolePath {
  std::string role;
  std::string path;
};

// Throws Error, before anything is written, when an output is one of the
// inputs or two outputs are one file. Empty paths are skipped.
void refuseOverlaps(const std::vector<RolePath>& inputs, const std::vector<RolePath>& outputs);

}  // namespace shakebox::files
