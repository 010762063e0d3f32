#pragma once
// fsync helpers: what HDF5 writes sits in the page cache until the kernel
// writes it back; a power cut loses whatever was not synced.
#include <string>

namespace shakebox::traj {

// Makes the file's contents durable. Throws traj::Error naming the path.
void syncFile(const std::string& path);
// The same through an open descriptor (the file may have been renamed).
void syncDescriptor(int fd, const std::string& path);
// Makes the file's directory entry (a creation or rename) durable; best
// effort, as some filesystems refuse to sync a folder.
void syncFolderOf(const std::string& path);

// A write that failed (traj::WriteError), in one line (files::failedWrite).
[[noreturn]] void throwFailedWrite(const std::string& path, const std::string& what);

}  // namespace shakebox::traj
