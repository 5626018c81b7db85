// locshade-replay: replays a stroke log against a glTF animation
// (replay_command.cpp), finds where to paint (`pick`, pick_command.cpp), or
// checks a run against goldens (`compare`, compare_command.cpp).
// cli/ only parses arguments, prints, and picks the exit code: 0 success, 2
// invalid input or usage, 1 any other failure (and for compare, 3: frames
// differ from the goldens); the engine does the work.
#include <cstring>

#include "commands.h"
#include "gpu/host_allocator.h"

int main(int argc, char** argv) {
  // glibc's trim and mmap thresholds for llvmpipe's per-frame memory and the
  // RBF solves' matrices (the measured reasons: gpu/host_allocator.h).
  locshade::gpu::tuneHostAllocator();
  if (argc > 1 && std::strcmp(argv[1], "pick") == 0)
    return locshade::cli::runPickCommand(argc - 1, argv + 1);
  if (argc > 1 && std::strcmp(argv[1], "compare") == 0)
    return locshade::cli::runCompareCommand(argc - 1, argv + 1);
  return locshade::cli::runReplayCommand(argc, argv);
}
