#include "engine/app/allocator.h"

#include <cstdlib>  // defines __GLIBC__ on glibc

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace frond::app {

// lavapipe's threads free and regrow their working memory every frame; with glibc's defaults
// the freed top of each arena goes back to the kernel and every page faults in again on the
// next frame. Measured on the project's 2-core machine (shared, loaded), 100 plants, 640x360:
//   perf stat -e page-faults frond bench --plants 100 --frames F --warmup 0 --size 640x360
//       --paths gpu --repeats 1 --samples 4        (F = 5 and 25: per frame = difference / 20)
//   glibc defaults                                   67,668 -> 77,523: about 490 faults a frame
//   GLIBC_TUNABLES trim 64 MiB, top pad 16 MiB, mmap 32 MiB   66,336 -> 66,573: about 12
//   trim 512 MiB, top pad 64 MiB, mmap 32 MiB                 no fewer (67,956 -> 66,459)
// so the smaller setting, made here with mallopt. At 10 plants this machine showed no churn
// either way (strace -c -f: the same mprotect/madvise counts for 10 and 40 frames). Blocks
// over 32 MiB, glibc's mmap ceiling, are still mapped afresh each time (1000 plants and up).
bool tuneAllocator() {
#if defined(__GLIBC__)
    constexpr int kMiB = 1 << 20;
    constexpr int kTrimMiB = 64, kTopPadMiB = 16;
    bool ok = mallopt(M_TRIM_THRESHOLD, kTrimMiB * kMiB) == 1;
    ok = mallopt(M_TOP_PAD, kTopPadMiB * kMiB) == 1 && ok;
    // 32 MiB is glibc's ceiling (HEAP_MAX_SIZE / 2 on 64-bit); mallopt refuses more.
    ok = mallopt(M_MMAP_THRESHOLD, 32 * kMiB) == 1 && ok;
    return ok;
#else
    return false;
#endif
}

}  // namespace frond::app
