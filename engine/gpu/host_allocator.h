#pragma once
// glibc's malloc tuned for a process that renders frames with lavapipe. Call
// it first thing in main() (the CLI and the frame benchmark do), before any
// thread starts. Measured on the 2-core machine (Mesa 22.3.6, glibc 2.36):
//  - llvmpipe frees and re-allocates its per-frame bins (~42 MB for a
//    124k-triangle frame at 1280x720, valgrind massif). With glibc's dynamic
//    trim threshold the freed top of each heap goes back to the kernel every
//    frame and faults in again (~4,000 page faults a frame: 16.7 instead of
//    11.7 ms, ../shared/guide/pitfalls.md).
//  - The peak RSS of the 120-frame ogre replay was the same with thresholds of
//    8, 16, 32, 64 and 256 MiB (326-336 MB): it is memory in use (llvmpipe's
//    bins, OpenImageIO, shared libraries), not memory kept, so the threshold
//    only trades time and the large one is chosen (it also covers the bins of
//    a 1M-vertex frame).
//  - Setting the trim threshold freezes glibc's mmap threshold at 128 KiB, so
//    every frame image (3.7 MB) and every large Eigen matrix of an RBF solve
//    would be a fresh mmap whose pages fault in (a frame's readback copy 2.7
//    instead of 0.4 ms; about half the time of a dense solve at l = 2,900):
//    the mmap threshold is raised to the same value.
#include <cstddef>

namespace locshade::gpu {

// Both thresholds (bytes): 256 MiB, for the reasons above.
constexpr std::size_t kHostAllocatorThreshold = std::size_t{256} * 1024 * 1024;

// Sets M_TRIM_THRESHOLD and M_MMAP_THRESHOLD to kHostAllocatorThreshold; does
// nothing where the C library is not glibc.
void tuneHostAllocator();

}  // namespace locshade::gpu
