// locshade-replay: replays a stroke log against a glTF animation
// (replay_command.cpp), or runs a subcommand: says what a scene holds and how
// a replay sees it (`info`), finds where to paint (`pick`),
// assembles the chunks of a render-farm split (`assemble`), checks a run
// against goldens (`compare`).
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
  using Command = int (*)(int, char**);
  const struct {
    const char* name;
    Command run;
  } subcommands[] = {
      {"info", locshade::cli::runInfoCommand},
      {"pick", locshade::cli::runPickCommand},
      {"assemble", locshade::cli::runAssembleCommand},
      {"compare", locshade::cli::runCompareCommand},
  };
  for (const auto& sub : subcommands)
    if (argc > 1 && std::strcmp(argv[1], sub.name) == 0) return sub.run(argc - 1, argv + 1);
  return locshade::cli::runReplayCommand(argc, argv);
}
