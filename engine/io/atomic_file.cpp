#include "io/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <string>

#include "error.h"

namespace locshade::io {

std::filesystem::path temporaryPathFor(const std::filesystem::path& path) {
  static std::atomic<unsigned> counter{0};
  const std::string name = ".tmp-" + std::to_string(::getpid()) + "-" +
                           std::to_string(counter.fetch_add(1)) + "-" + path.filename().string();
  return path.parent_path() / name;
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
    std::FILE* f = std::fopen(temp.c_str(), "wb");
    if (!f) throw Error("cannot create " + temp.string(), Error::Kind::Runtime);
    const std::size_t written = std::fwrite(bytes.data(), 1, bytes.size(), f);
    const bool flushed = std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
    if (std::fclose(f) != 0 || written != bytes.size() || !flushed)
      throw Error("cannot write " + path.string() + " (disk full?)", Error::Kind::Runtime);
  });
}

}  // namespace locshade::io
