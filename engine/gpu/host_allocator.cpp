#include "gpu/host_allocator.h"

#ifdef __GLIBC__
#include <malloc.h>
#endif

namespace locshade::gpu {

void tuneHostAllocator() {
#ifdef __GLIBC__
  mallopt(M_TRIM_THRESHOLD, static_cast<int>(kHostAllocatorThreshold));
  mallopt(M_MMAP_THRESHOLD, static_cast<int>(kHostAllocatorThreshold));
#endif
}

}  // namespace locshade::gpu
