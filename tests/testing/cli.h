// Running a command-line tool from a test, as a user's shell does: the
// command in a folder, its exit code, both streams, and the peak memory of
// the children so far.
#pragma once

#include <sys/resource.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "testing/assets.h"

namespace locshade::testing {

struct CliRun {
  int code = -1;
  std::string out, err;
  long peakMiB = 0;  // the largest resident set of any child so far (getrusage)
};

// Runs `[env] binary <args>` in `cwd` (a shell command line: quote paths);
// the streams go through files in `cwd`, so a long output cannot block.
inline CliRun runCli(const std::string& binary, const std::string& args,
                     const std::filesystem::path& cwd, const std::string& env = "") {
  const std::filesystem::path out = cwd / ".stdout", err = cwd / ".stderr";
  const std::string command = "cd '" + cwd.string() + "' && " + env + " " + binary + " " + args +
                              " >'" + out.string() + "' 2>'" + err.string() + "'";
  const int status = std::system(command.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = readFile(out);
  r.err = readFile(err);
  rusage usage{};
  getrusage(RUSAGE_CHILDREN, &usage);
  r.peakMiB = usage.ru_maxrss / 1024;
  return r;
}

}  // namespace locshade::testing

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << (haystack)
