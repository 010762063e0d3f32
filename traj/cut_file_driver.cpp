#include "traj/cut_file_driver.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <new>
#include <string>
#include <vector>

#include "traj/error.h"

namespace shakebox::traj {

namespace {

// HDF5's public part first: the library hands back H5FD_t* and the driver
// finds its own fields behind it.
constexpr haddr_t kMaxAddress = static_cast<haddr_t>(1) << 62;

struct CutFile {
  H5FD_t pub;
  int fd = -1;
  haddr_t eoa = 0;
  haddr_t physical_bytes = 0;
  haddr_t recorded_bytes = kMaxAddress;  // from the superblock
  dev_t device = 0;
  ino_t inode = 0;
};

std::uint64_t littleEndian(const unsigned char* p, int bytes) {
  std::uint64_t v = 0;
  for (int k = bytes - 1; k >= 0; --k) v = (v << 8) | p[k];
  return v;
}

// Facts the superblock records, read from the bytes. The superblock sits at
// 0 or, after a user block, at 512, 1024, 2048 ...
SuperblockFacts parseSuperblock(int fd, haddr_t physical_bytes) {
  static const unsigned char kSignature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  SuperblockFacts facts;
  for (haddr_t at = 0; at + 64 <= physical_bytes; at = at == 0 ? 512 : 2 * at) {
    unsigned char b[160] = {};
    if (::pread(fd, b, sizeof b, static_cast<off_t>(at)) < 64) return facts;
    if (std::memcmp(b, kSignature, 8) != 0) continue;
    const int version = b[8];
    int offset_bytes = 0, base_at = 0, root_at = 0;
    if (version >= 2) {  // signature, version, sizes, flags, base, extension, end of file, root
      offset_bytes = b[9];
      base_at = 12;
      root_at = base_at + 3 * offset_bytes;
    } else {  // 0/1: four versions, sizes, K values, flags, base, free space, eof, driver, root
              // entry
      offset_bytes = b[13];
      base_at = version == 1 ? 28 : 24;
      root_at = base_at + 4 * offset_bytes + offset_bytes;  // the root entry's header address
    }
    const int length_bytes = version >= 2 ? b[10] : b[14];
    if ((offset_bytes != 4 && offset_bytes != 8) || (length_bytes != 4 && length_bytes != 8))
      return facts;
    facts.offset_bytes = offset_bytes;
    facts.length_bytes = length_bytes;
    facts.base_address = static_cast<haddr_t>(littleEndian(b + base_at, offset_bytes));
    facts.recorded_bytes = facts.base_address + static_cast<haddr_t>(littleEndian(
                                                    b + base_at + 2 * offset_bytes, offset_bytes));
    facts.root_header = static_cast<haddr_t>(littleEndian(b + root_at, offset_bytes));
    return facts;
  }
  return facts;
}

CutFile* self(H5FD_t* file) {
  return reinterpret_cast<CutFile*>(file);
}
const CutFile* self(const H5FD_t* file) {
  return reinterpret_cast<const CutFile*>(file);
}

H5FD_t* openCut(const char* name, unsigned flags, hid_t /*fapl*/, haddr_t /*maxaddr*/) {
  if ((flags & (H5F_ACC_RDWR | H5F_ACC_CREAT | H5F_ACC_TRUNC)) != 0) return nullptr;
  const int fd = ::open(name, O_RDONLY);
  if (fd < 0) return nullptr;
  struct stat info {};
  if (::fstat(fd, &info) != 0) {
    ::close(fd);
    return nullptr;
  }
  // HDF5 frees the struct through closeCut; calloc keeps the public part
  // zeroed as the library expects.
  void* memory = std::calloc(1, sizeof(CutFile));
  if (memory == nullptr) {
    ::close(fd);
    return nullptr;
  }
  CutFile* file = new (memory) CutFile();
  file->fd = fd;
  file->physical_bytes = static_cast<haddr_t>(info.st_size);
  file->recorded_bytes = parseSuperblock(fd, file->physical_bytes).recorded_bytes;
  file->device = info.st_dev;
  file->inode = info.st_ino;
  return &file->pub;
}

herr_t closeCut(H5FD_t* file) {
  CutFile* f = self(file);
  const int status = ::close(f->fd);
  f->~CutFile();
  std::free(f);
  return status == 0 ? 0 : -1;
}

int compareCut(const H5FD_t* a, const H5FD_t* b) {
  const CutFile* x = self(a);
  const CutFile* y = self(b);
  if (x->device != y->device) return x->device < y->device ? -1 : 1;
  if (x->inode != y->inode) return x->inode < y->inode ? -1 : 1;
  return 0;
}

herr_t queryCut(const H5FD_t* /*file*/, unsigned long* flags) {
  // SWMR reads are allowed: a killed writer's file is cut short as often as
  // a finished one.
  if (flags != nullptr)
    *flags = H5FD_FEAT_AGGREGATE_METADATA | H5FD_FEAT_ACCUMULATE_METADATA | H5FD_FEAT_DATA_SIEVE |
             H5FD_FEAT_AGGREGATE_SMALLDATA | H5FD_FEAT_SUPPORTS_SWMR_IO;
  return 0;
}

haddr_t eoaCut(const H5FD_t* file, H5FD_mem_t /*type*/) {
  return self(file)->eoa;
}

herr_t setEoaCut(H5FD_t* file, H5FD_mem_t /*type*/, haddr_t addr) {
  self(file)->eoa = addr;
  return 0;
}

// HDF5 compares the end of file with the length its superblock records
// before it sets the end of the address space, and refuses a shorter file:
// the recorded length (or, when unknown, an end beyond any address) lets it
// open; reads stay bounded by the address space (readCut).
haddr_t eofCut(const H5FD_t* file, H5FD_mem_t /*type*/) {
  const CutFile* f = self(file);
  return std::max({f->recorded_bytes, f->physical_bytes, f->eoa});
}

herr_t handleCut(H5FD_t* file, hid_t /*fapl*/, void** handle) {
  if (handle == nullptr) return -1;
  *handle = &self(file)->fd;
  return 0;
}

herr_t readCut(H5FD_t* file, H5FD_mem_t /*type*/, hid_t /*dxpl*/, haddr_t addr, size_t size,
               void* buffer) {
  CutFile* f = self(file);
  if (addr == HADDR_UNDEF || addr + size < addr || addr + size > f->eoa) return -1;
  auto* out = static_cast<unsigned char*>(buffer);
  while (size > 0) {
    const ssize_t got = ::pread(f->fd, out, size, static_cast<off_t>(addr));
    if (got < 0) {
      if (errno == EINTR) continue;
      return -1;
    }
    if (got == 0) {
      // Past the physical end: the part that was cut away reads as zeros.
      std::memset(out, 0, size);
      return 0;
    }
    out += got;
    addr += static_cast<haddr_t>(got);
    size -= static_cast<size_t>(got);
  }
  return 0;
}

herr_t writeCut(H5FD_t*, H5FD_mem_t, hid_t, haddr_t, size_t, const void*) {
  return -1;
}

herr_t truncateCut(H5FD_t*, hid_t, hbool_t) {
  return 0;
}

H5FD_class_t makeClass() {
  H5FD_class_t c{};
  c.name = "shakebox_cut_file";
  c.maxaddr = kMaxAddress;
  c.fc_degree = H5F_CLOSE_WEAK;
  c.open = openCut;
  c.close = closeCut;
  c.cmp = compareCut;
  c.query = queryCut;
  c.get_eoa = eoaCut;
  c.set_eoa = setEoaCut;
  c.get_eof = eofCut;
  c.get_handle = handleCut;
  c.read = readCut;
  c.write = writeCut;
  c.truncate = truncateCut;
  const H5FD_mem_t free_list_map[H5FD_MEM_NTYPES] = H5FD_FLMAP_DICHOTOMY;
  std::copy(std::begin(free_list_map), std::end(free_list_map), std::begin(c.fl_map));
  return c;
}

}  // namespace

haddr_t cutFileUnknownLength() {
  return kMaxAddress;
}

SuperblockFacts readSuperblockFacts(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) return {};
  struct stat info {};
  SuperblockFacts facts;
  if (::fstat(fd, &info) == 0) facts = parseSuperblock(fd, static_cast<haddr_t>(info.st_size));
  ::close(fd);
  return facts;
}

namespace {

// Reads `size` bytes at `at`; false when any of them lies past `file_bytes`.
bool readInside(int fd, std::uint64_t at, std::uint64_t size, std::uint64_t file_bytes,
                std::vector<unsigned char>& out) {
  constexpr std::uint64_t kMaxChunkBytes = 1 << 24;
  if (size > kMaxChunkBytes || at > file_bytes || size > file_bytes - at) return false;
  out.assign(size, 0);
  return ::pread(fd, out.data(), size, static_cast<off_t>(at)) == static_cast<ssize_t>(size);
}

}  // namespace

bool objectHeaderInside(const std::string& path, const SuperblockFacts& facts, haddr_t address,
                        std::uint64_t file_bytes) {
  if (address == HADDR_UNDEF) return false;
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) return false;
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  const int offset_bytes = facts.offset_bytes, length_bytes = facts.length_bytes;
  // Chunk 0, then every continuation chunk it names: their messages hold the
  // links HDF5 follows and the addresses of any dense link storage.
  struct Chunk {
    std::uint64_t at, size;
    bool first;
  };
  std::vector<Chunk> chunks;
  std::vector<unsigned char> b;
  const std::uint64_t at = facts.base_address + address;
  // The longest prefix: 6 bytes, times, attribute phase, an 8-byte size.
  if (!readInside(fd, at, 48, file_bytes, b)) return false;
  int version = 0, message_start = 0;
  bool creation_order = false;
  if (std::memcmp(b.data(), "OHDR", 4) == 0) {
    // Version 2: signature, version, flags, [times], [attribute phase],
    // size of chunk 0 in 1, 2, 4 or 8 bytes, chunk 0, checksum.
    version = 2;
    const unsigned flags = b[5];
    creation_order = (flags & 0x04) != 0;
    message_start = 6 + ((flags & 0x20) ? 16 : 0) + ((flags & 0x10) ? 4 : 0);
    const int size_bytes = 1 << (flags & 3);
    const std::uint64_t size = littleEndian(b.data() + message_start, size_bytes);
    message_start += size_bytes;
    chunks.push_back({at, message_start + size + 4, true});
  } else if (b[0] == 1) {
    // Version 1: version, reserved, message count, references, header size.
    version = 1;
    message_start = 16;
    chunks.push_back({at, 16 + littleEndian(b.data() + 8, 4), true});
  } else {
    return false;
  }
  for (std::size_t c = 0; c < chunks.size(); ++c) {
    if (c > 64) return false;  // a loop of continuations: damaged
    if (!readInside(fd, chunks[c].at, chunks[c].size, file_bytes, b)) return false;
    std::size_t p = chunks[c].first ? message_start : (version == 2 ? 4 : 0);
    const std::size_t checksum = version == 2 ? 4 : 0;
    if (b.size() < p + checksum) return false;  // shorter than its own prefix: damaged
    const std::size_t end = b.size() - checksum;
    const std::size_t message_header = version == 2 ? 4 + (creation_order ? 2 : 0) : 8;
    while (p + message_header <= end) {
      unsigned type = 0;
      std::size_t size = 0;
      if (version == 2) {
        type = b[p];
        size = littleEndian(&b[p + 1], 2);
      } else {
        type = static_cast<unsigned>(littleEndian(&b[p], 2));
        size = littleEndian(&b[p + 2], 2);
      }
      p += message_header;
      if (p + size > end) break;
      const unsigned char* data = b.data() + p;
      if (type == 0x10 && size >= static_cast<std::size_t>(offset_bytes + length_bytes)) {
        chunks.push_back({facts.base_address + littleEndian(data, offset_bytes),
                          littleEndian(data + offset_bytes, length_bytes), false});
      } else if (type == 0x02 && size >= 2) {
        // Link info: dense link storage lives in a fractal heap and a B-tree.
        std::size_t q = 2 + ((data[1] & 1) ? 8 : 0);
        for (int k = 0; k < 2 && q + offset_bytes <= size; ++k, q += offset_bytes) {
          const std::uint64_t where = littleEndian(data + q, offset_bytes);
          const bool undefined =
              offset_bytes == 8 ? where == ~std::uint64_t(0) : where == 0xffffffffu;
          const std::uint64_t start = facts.base_address + where;
          if (!undefined && (start < where || start > file_bytes || file_bytes - start < 64))
            return false;
        }
      }
      p += size;
      if (version == 1) p = (p + 7) & ~std::size_t(7);
    }
  }
  return true;
}

hid_t cutFileAccessProps() {
  static const H5FD_class_t kClass = makeClass();
  static const hid_t kDriver = H5FDregister(&kClass);
  if (kDriver < 0) throw Error("cannot register the HDF5 driver for files cut short");
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  if (fapl < 0 || H5Pset_driver(fapl, kDriver, nullptr) < 0)
    throw Error("cannot select the HDF5 driver for files cut short");
  return fapl;
}

}  // namespace shakebox::traj
