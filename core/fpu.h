#pragma once
// Subnormal numbers make the Gear loops ~10x slower: the high-order scaled
// derivatives of a grain at rest decay towards zero and spend most steps in
// the subnormal range, where every operation takes a microcode trap. The
// engine therefore computes with flush-to-zero and denormals-are-zero
// (values below 2.2e-308 become 0, far below any physical resolution). The
// mode is set for the duration of a scope and restored after, on every thread
// that computes, so results do not depend on the thread count.
#if defined(__SSE__)
#include <xmmintrin.h>
#endif

namespace shakebox {

class FlushSubnormals {
 public:
  FlushSubnormals() {
#if defined(__SSE__)
    saved_ = _mm_getcsr();
    _mm_setcsr(saved_ | 0x8040u);  // FTZ (bit 15) | DAZ (bit 6)
#endif
  }
  ~FlushSubnormals() {
#if defined(__SSE__)
    _mm_setcsr(saved_);
#endif
  }
  FlushSubnormals(const FlushSubnormals&) = delete;
  FlushSubnormals& operator=(const FlushSubnormals&) = delete;

 private:
  unsigned saved_ = 0;
};

}  // namespace shakebox
