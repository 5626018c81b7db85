#include "io/atomic_file.h"

#include <signal.h>
#include <sys/types.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <string>

#include "error.h"

namespace locshade::io {

std::filesystem::path temporaryPathFor(const std::filesystem::path& path) {
  static std::atomic<unsigned> counter{0};
  const std::string name = ".tmp-" + std::to_string(::getpid()) + "-" +
                           std::to_string(counter.fetch_add(1)) + "-" + path.filename().string();
  return path.parent_path() / name;
}

namespace {

// Parses "<digits>-" at the front of `s` into `value` and drops it from `s`.
bool takeNumber(std::string_view& s, unsigned long& value) {
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec != std::errc() || end == s.data() || end == s.data() + s.size() || *end != '-')
    return false;
  s.remove_prefix(static_cast<std::size_t>(end - s.data()) + 1);
  return true;
}

bool processIsAlive(unsigned long pid) {
  if (pid == 0 || pid > 0x3fffffffUL) return false;
  const auto id = static_cast<pid_t>(pid);
  if (id == ::getpid()) return false;  // ours from an earlier life of this pid: nothing written yet
  return ::kill(id, 0) == 0 || errno == EPERM;
}

}  // namespace

std::size_t removeStaleTemporaries(const std::filesystem::path& dir,
                                   const std::function<bool(std::string_view name)>& isOutput) {
  std::size_t removed = 0;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    std::string_view rest = name;
    constexpr std::string_view kPrefix = ".tmp-";
    if (!rest.starts_with(kPrefix)) continue;
    rest.remove_prefix(kPrefix.size());
    unsigned long pid = 0, counter = 0;
    if (!takeNumber(rest, pid) || !takeNumber(rest, counter) || !isOutput(rest)) continue;
    std::error_code typeError;
    if (!it->is_regular_file(typeError) || processIsAlive(pid)) continue;
    std::error_code removeError;
    if (std::filesystem::remove(it->path(), removeError)) ++removed;
  }
  return removed;
}

void writeAtomically(const std::filesystem::path& path,
                     const std::function<void(const std::filesystem::path& temp)>& write) {
  const std::filesystem::path temp = temporaryPathFor(path);
  try {
    write(temp);
    std::error_code ec;
    std::filesystem::rename(temp, path, ec);
    if (ec)
      throw Error("cannot rename " + temp.string() + " to " + path.string() + ": " + ec.message(),
                  Error::Kind::Runtime);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temp, ignored);
    throw;
  }
}

void writeFileAtomically(const std::filesystem::path& path, std::string_view bytes) {
  writeAtomically(path, [&](const std::filesystem::path& temp) {
    // Each failure says why (strerror), not only which file.
    std::FILE* f = std::fopen(temp.c_str(), "wb");
    if (!f)
      throw Error("cannot write " + path.string() + ": cannot create its temporary file " +
                      temp.filename().string() + " there: " + std::strerror(errno),
                  Error::Kind::Runtime);
    const auto why = [] { return errno != 0 ? errno : EIO; };
    int error = 0;
    errno = 0;
    if (std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size()) error = why();
    if (error == 0 && (std::fflush(f) != 0 || ::fsync(::fileno(f)) != 0)) error = why();
    if (std::fclose(f) != 0 && error == 0) error = why();
    if (error != 0)
      throw Error("cannot write " + path.string() + ": " + std::strerror(error),
                  Error::Kind::Runtime);
  });
}

}  // namespace locshade::io
