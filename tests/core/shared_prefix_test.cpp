// SharedPrefixArrays: the first elements are one copy seen through every
// array, the rest each array's own.
#include <gtest/gtest.h>

#include "core/shared_prefix.h"

#include <unistd.h>

#include <cstdint>

namespace shakebox {
namespace {

TEST(SharedPrefixArrays, ThePrefixIsOneCopyTheRestEachArraysOwn) {
  // A prefix that ends mid-page, as the engine's grains do.
  constexpr std::size_t kCount = 5000, kShared = 4321, kCopies = 3;
  SharedPrefixArrays a;
  ASSERT_TRUE(a.allocate(kCount, kShared, kCopies));
  ASSERT_EQ(a.copies(), kCopies);
  for (std::size_t c = 0; c < kCopies; ++c)
    for (std::size_t i = 0; i < kCount; ++i) ASSERT_EQ(a[c][i], 0.0) << c << " " << i;
  for (std::size_t i = 0; i < kCount; ++i) a[1][i] = static_cast<double>(i) + 0.5;
  for (std::size_t c = 0; c < kCopies; ++c) {
    for (std::size_t i = 0; i < kShared; ++i)
      ASSERT_EQ(a[c][i], static_cast<double>(i) + 0.5) << "shared, copy " << c << " at " << i;
    for (std::size_t i = kShared; i < kCount; ++i)
      ASSERT_EQ(a[c][i], c == 1 ? static_cast<double>(i) + 0.5 : 0.0)
          << "own, copy " << c << " at " << i;
  }
  a[2][kShared] = -1.0;
  EXPECT_EQ(a[0][kShared], 0.0);
  EXPECT_EQ(a[1][kShared], static_cast<double>(kShared) + 0.5);
}

TEST(SharedPrefixArrays, NothingSharedOrAllSharedAndReallocation) {
  SharedPrefixArrays a;
  ASSERT_TRUE(a.allocate(100, 0, 2));  // two separate arrays
  a[0][5] = 1.0;
  EXPECT_EQ(a[1][5], 0.0);
  ASSERT_TRUE(a.allocate(512, 512, 2));  // all shared, a whole page
  EXPECT_EQ(a[0][5], 0.0) << "a new allocation starts from zeros";
  a[0][511] = 2.0;
  EXPECT_EQ(a[1][511], 2.0);
  EXPECT_FALSE(a.allocate(10, 11, 2)) << "more shared than there are";
  EXPECT_FALSE(a.allocate(10, 5, 0));
  EXPECT_EQ(a.copies(), 0u);
}

// Separate arrays can begin at chosen places in their pages (so that loops
// over several do not alias in the low address bits); each is still its own,
// whole and zeroed. A shared prefix fixes where they begin.
TEST(SharedPrefixArrays, SeparateArraysBeginWhereAskedInTheirPages) {
  const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  constexpr std::size_t kCount = 3000, kCopies = 16;
  SharedPrefixArrays a;
  ASSERT_TRUE(a.allocate(kCount, 0, kCopies, 128, 320));
  for (std::size_t c = 0; c < kCopies; ++c) {
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(a[c]) % page, (128 + c * 320) % page) << c;
    for (std::size_t i = 0; i < kCount; ++i) ASSERT_EQ(a[c][i], 0.0) << c << " " << i;
    for (std::size_t i = 0; i < kCount; ++i) a[c][i] = static_cast<double>(c);
  }
  for (std::size_t c = 0; c < kCopies; ++c)
    for (std::size_t i = 0; i < kCount; ++i) ASSERT_EQ(a[c][i], static_cast<double>(c)) << c;
  EXPECT_FALSE(a.allocate(kCount, 0, 2, 4, 0)) << "not a multiple of 8";
  EXPECT_FALSE(a.allocate(kCount, 0, 2, 0, 12)) << "not a multiple of 8";
  EXPECT_FALSE(a.allocate(kCount, 100, 2, 64, 0)) << "a shared prefix fixes where they begin";
  ASSERT_TRUE(a.allocate(kCount, 0, 2));
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(a[1]) % page, 0u) << "by default at a page's start";
}

}  // namespace
}  // namespace shakebox
