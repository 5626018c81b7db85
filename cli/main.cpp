// locshade-replay: replays a stroke log against a glTF animation
// (replay_command.cpp), or finds where to paint (`pick`, pick_command.cpp).
// cli/ only parses arguments, prints, and picks the exit code: 0 success, 2
// invalid input or usage, 1 any other failure; the engine does the work.
#include <malloc.h>

#include <cstring>

#include "commands.h"

int main(int argc, char** argv) {
  // llvmpipe frees and re-allocates its per-frame memory; without this glibc
  // returns it to the kernel every frame (~4,000 page faults per 720p frame,
  // 16.7 ms instead of 11.7 ms; ../shared/guide/pitfalls.md).
  mallopt(M_TRIM_THRESHOLD, 256 * 1024 * 1024);
  // Setting the trim threshold freezes glibc's mmap threshold at 128 KiB, so
  // every large Eigen matrix of an RBF solve would be a fresh mmap whose pages
  // fault in (measured: about half the time of a dense solve at l = 2,900).
  mallopt(M_MMAP_THRESHOLD, 256 * 1024 * 1024);
  if (argc > 1 && std::strcmp(argv[1], "pick") == 0)
    return locshade::cli::runPickCommand(argc - 1, argv + 1);
  return locshade::cli::runReplayCommand(argc, argv);
}
