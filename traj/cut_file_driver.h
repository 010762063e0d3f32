#pragma once
// A read-only HDF5 file driver for files cut short (a power cut before the
// page cache reached the disk, an interrupted copy): HDF5 refuses a file
// shorter than its superblock says; this driver reports the recorded length
// and reads zeros past the physical end. The reader then trusts only data
// whose bytes lie inside the file (Reader's completeness checks) and a
// metadata block cut away fails its checksum instead of being believed.
#include <hdf5.h>

#include <cstdint>
#include <string>

namespace shakebox::traj {

// A file-access property list that opens files through the driver
// (read-only; writes fail). Throws traj::Error when the driver cannot be
// registered.
hid_t cutFileAccessProps();

// The length H5Fget_filesize reports for a file opened through the driver
// whose superblock could not be parsed: it is at least this.
haddr_t cutFileUnknownLength();

// What the superblock records, read from the file's bytes (no library):
// the length and, to check it is still there, the root group's header.
struct SuperblockFacts {
  haddr_t base_address = 0;
  haddr_t recorded_bytes = cutFileUnknownLength();
  haddr_t root_header = HADDR_UNDEF;
  int offset_bytes = 8, length_bytes = 8;
};
SuperblockFacts readSuperblockFacts(const std::string& path);

// True when the object header at `address` (every chunk: its links,
// dataspace, layout; and the start of any dense link storage) lies within
// the first `file_bytes` of the file. HDF5 1.10
// cannot shut down cleanly after it failed to load a header cut in half
// ("infinite loop closing library"), so a reader of a file cut short asks
// first.
bool objectHeaderInside(const std::string& path, const SuperblockFacts& facts, haddr_t address,
                        std::uint64_t file_bytes);

}  // namespace shakebox::traj
