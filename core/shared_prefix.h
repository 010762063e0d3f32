#pragma once
// Several arrays of doubles that share their first `shared` elements — one
// copy in memory, seen through each of them — and each have their own rest.
//
// For the steps in flight (core/simulation_pipeline.cpp): a grain's predicted
// y and force sums are written by one step and read by the next one after
// another, so one copy serves them all, while the walls' (the last places)
// differ from step to step. Separate arrays per step would send each step's
// copy through main memory; the shared one stays in cache. The pair kernel
// reads and writes them by place, through one pointer per step.
//
// Linux: the shared part is a memfd mapped once per array, each mapping
// followed by pages of its own. Where that is not available, allocate()
// says so and the caller does without.
#include <cstddef>
#include <vector>

namespace shakebox {

class SharedPrefixArrays {
 public:
  SharedPrefixArrays() = default;
  SharedPrefixArrays(const SharedPrefixArrays&) = delete;
  SharedPrefixArrays& operator=(const SharedPrefixArrays&) = delete;
  ~SharedPrefixArrays();

  // `copies` arrays of `count` doubles, zeroed, the first `shared` of them
  // common to all; false (and none) where the system cannot map them.
  //
  // Where nothing is shared, copy k begins (first_byte + k·copy_step_bytes)
  // modulo the page size bytes into its first page (multiples of 8; false
  // otherwise): arrays that one loop reads and writes side by side then do
  // not begin at the same place in their pages, where a load from one
  // waits on a store to another with the same address bits below 4096
  // ("4K aliasing": the paper box's step ran ~2-3 % slower with all five of
  // its force and predicted-state arrays page-aligned). A shared prefix
  // fixes where each array starts within its page, so both must be 0.
  bool allocate(std::size_t count, std::size_t shared, std::size_t copies,
                std::size_t first_byte = 0, std::size_t copy_step_bytes = 0);
  std::size_t copies() const { return view_.size(); }
  std::size_t count() const { return count_; }
  double* operator[](std::size_t copy) const { return view_[copy]; }

 private:
  void release();
  std::vector<double*> view_;
  std::vector<void*> mapping_;
  std::size_t count_ = 0, mapping_bytes_ = 0;
  int fd_ = -1;
};

}  // namespace shakebox
