#include "scene/load_files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <optional>
#include <system_error>

#include "scene/load.h"

namespace locshade::scene::detail {
namespace fs = std::filesystem;

namespace {

// Closes a POSIX descriptor on every path out.
struct Descriptor {
  int fd = -1;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

bool readAll(int fd, std::size_t size, std::vector<unsigned char>& out, std::string& why) {
  out.resize(size);
  std::size_t done = 0;
  while (done < size) {
    const ssize_t got = ::read(fd, out.data() + done, size - done);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) {
      why = got < 0 ? std::strerror(errno) : "file shrank while being read";
      return false;
    }
    done += static_cast<std::size_t>(got);
  }
  return true;
}

// "file:", "http:", "C:" (a scheme is letters, digits, '+', '-', '.' then ':').
bool hasScheme(const std::string& uri) {
  const auto colon = uri.find(':');
  if (colon == std::string::npos || colon == 0) return false;
  if (!std::isalpha(static_cast<unsigned char>(uri[0]))) return false;
  for (std::size_t i = 1; i < colon; ++i) {
    const auto c = static_cast<unsigned char>(uri[i]);
    if (!std::isalnum(c) && c != '+' && c != '-' && c != '.') return false;
  }
  return true;
}

// Why a (percent-decoded) relative URI may not be used, before touching disk.
std::optional<std::string> lexicalRefusal(const std::string& uri) {
  if (uri.empty()) return "is empty";
  if (uri.find('\0') != std::string::npos) return "contains a NUL byte";
  if (uri[0] == '/' || uri[0] == '\\') return "is an absolute path";
  if (hasScheme(uri)) return "has a URI scheme (only relative paths are allowed)";
  const fs::path normal = fs::path(uri).lexically_normal();
  if (!normal.empty() && *normal.begin() == "..") return "escapes the asset folder";
  if (normal.empty() || normal == "." || normal == "./")
    return "is not a regular file (the folder)";
  return std::nullopt;
}

bool isInside(const fs::path& path, const fs::path& folder) {
  const fs::path relative = path.lexically_relative(folder);
  return !relative.empty() && *relative.begin() != ".." && relative != ".";
}

// Resolves `joined` (tinygltf's base_dir + uri) to a contained regular file,
// or records why not. Paths not under baseDir (tinygltf's "./" retry) are
// refused without a record.
std::optional<fs::path> resolve(FileGate& gate, const std::string& joined) {
  if (joined.compare(0, gate.baseDir.size(), gate.baseDir) != 0) return std::nullopt;
  const std::string uri = joined.substr(gate.baseDir.size());
  auto refuse = [&](const std::string& why) -> std::optional<fs::path> {
    gate.refusals.push_back("refused '" + uri + "': " + why);
    return std::nullopt;
  };
  if (gate.folder.empty()) return refuse("no asset folder (loaded from memory)");
  if (auto why = lexicalRefusal(uri)) return refuse(*why);
  std::error_code ec;
  const fs::path real = fs::canonical(gate.folder / uri, ec);
  if (ec) return refuse("cannot be resolved: " + ec.message());
  if (!isInside(real, gate.folder)) return refuse("resolves outside the asset folder");
  const fs::file_status status = fs::status(real, ec);
  if (ec || !fs::is_regular_file(status)) return refuse("is not a regular file");
  const auto size = fs::file_size(real, ec);
  if (ec || size > kMaxFileBytes) return refuse("is larger than the 1 GiB cap");
  return real;
}

bool fileExists(const std::string& path, void* user) {
  return resolve(*static_cast<FileGate*>(user), path).has_value();
}

std::string expandFilePath(const std::string& path, void*) {
  return path;
}

bool readWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                   void* user) {
  auto& gate = *static_cast<FileGate*>(user);
  const auto real = resolve(gate, path);
  if (!real) return false;
  std::string why;
  if (readRegularFile(*real, kMaxFileBytes, false, *out, why)) return true;
  gate.refusals.push_back("refused '" + path + "': " + why);
  if (err) *err += why;
  return false;
}

bool writeWholeFile(std::string*, const std::string&, const std::vector<unsigned char>&, void*) {
  return false;
}

}  // namespace

bool readRegularFile(const fs::path& path, std::uint64_t cap, bool followLinks,
                     std::vector<unsigned char>& out, std::string& why) {
  // O_NONBLOCK: opening a FIFO must not hang; fstat then refuses it.
  const int flags = O_RDONLY | O_CLOEXEC | O_NONBLOCK | (followLinks ? 0 : O_NOFOLLOW);
  Descriptor file{::open(path.c_str(), flags)};
  if (file.fd < 0) {
    why = std::strerror(errno);
    return false;
  }
  struct stat info {};
  if (::fstat(file.fd, &info) != 0 || !S_ISREG(info.st_mode)) {
    why = "is not a regular file";
    return false;
  }
  if (static_cast<std::uint64_t>(info.st_size) > cap) {
    why = "is " + std::to_string(info.st_size) + " bytes, over the cap of " + std::to_string(cap);
    return false;
  }
  return readAll(file.fd, static_cast<std::size_t>(info.st_size), out, why);
}

FileGate makeGate(const fs::path& file) {
  return makeFolderGate(fs::absolute(file).parent_path());
}

FileGate makeFolderGate(const fs::path& folder) {
  FileGate gate;
  if (folder.empty()) return gate;
  gate.folder = fs::canonical(fs::absolute(folder));
  gate.baseDir = gate.folder.string();
  if (gate.baseDir.empty() || gate.baseDir.back() != '/') gate.baseDir += '/';
  return gate;
}

tinygltf::FsCallbacks gateCallbacks(FileGate& gate) {
  tinygltf::FsCallbacks callbacks{};
  callbacks.FileExists = &fileExists;
  callbacks.ExpandFilePath = &expandFilePath;
  callbacks.ReadWholeFile = &readWholeFile;
  callbacks.WriteWholeFile = &writeWholeFile;
  callbacks.user_data = &gate;
  return callbacks;
}

}  // namespace locshade::scene::detail
