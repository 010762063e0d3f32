#include "core/shared_prefix.h"

#include <sys/mman.h>
#include <unistd.h>

namespace shakebox {

SharedPrefixArrays::~SharedPrefixArrays() {
  release();
}

void SharedPrefixArrays::release() {
  for (void* m : mapping_) munmap(m, mapping_bytes_);
  mapping_.clear();
  view_.clear();
  if (fd_ >= 0) close(fd_);
  fd_ = -1;
  count_ = mapping_bytes_ = 0;
}

bool SharedPrefixArrays::allocate(std::size_t count, std::size_t shared, std::size_t copies,
                                  std::size_t first_byte, std::size_t copy_step_bytes) {
  release();
  if (shared > count || copies == 0) return false;
  const auto page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  const bool staggered = first_byte != 0 || copy_step_bytes != 0;
  if (first_byte % sizeof(double) != 0 || copy_step_bytes % sizeof(double) != 0 ||
      (shared > 0 && staggered))
    return false;
  // The shared elements end on a page boundary, where each copy's own pages
  // begin: the array starts `lead` bytes into the first shared page.
  const std::size_t shared_bytes = shared * sizeof(double);
  const std::size_t lead = (page - shared_bytes % page) % page;
  const std::size_t shared_pages_bytes = lead + shared_bytes;
  // Staggered copies: one page more for where they begin.
  const std::size_t own_bytes =
      ((count - shared) * sizeof(double) + (staggered ? page : 0) + page - 1) / page * page;
  mapping_bytes_ = shared_pages_bytes + own_bytes;
  if (mapping_bytes_ == 0) return false;
  fd_ = memfd_create("shakebox-shared-prefix", MFD_CLOEXEC);
  if (fd_ < 0 || ftruncate(fd_, static_cast<off_t>(shared_pages_bytes)) != 0) {
    release();
    return false;
  }
  for (std::size_t k = 0; k < copies; ++k) {
    // Private zeroed pages for the whole array, the shared ones mapped over
    // their start.
    void* m =
        mmap(nullptr, mapping_bytes_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (m == MAP_FAILED) {
      release();
      return false;
    }
    mapping_.push_back(m);
    if (shared_pages_bytes > 0 && mmap(m, shared_pages_bytes, PROT_READ | PROT_WRITE,
                                       MAP_SHARED | MAP_FIXED, fd_, 0) == MAP_FAILED) {
      release();
      return false;
    }
    const std::size_t start = shared > 0 ? lead : (first_byte + k * copy_step_bytes) % page;
    view_.push_back(reinterpret_cast<double*>(static_cast<char*>(m) + start));
  }
  count_ = count;
  return true;
}

}  // namespace shakebox
