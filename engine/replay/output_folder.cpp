#include "replay/output_folder.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <system_error>

#include "error.h"

namespace locshade::replay {
namespace fs = std::filesystem;
namespace {

// The identity recorded by the run that wrote dir/report.json, or null.
nlohmann::json recordedIdentity(const fs::path& dir) {
  std::ifstream in(dir / "report.json");
  if (!in) return nullptr;
  const nlohmann::json report = nlohmann::json::parse(in, nullptr, false);
  if (!report.is_object() || !report.contains("identity")) return nullptr;
  return report["identity"];
}

std::string listed(const std::vector<fs::path>& frames) {
  std::string text;
  for (std::size_t i = 0; i < frames.size() && i < 3; ++i)
    text += (i ? ", " : "") + frames[i].filename().string();
  if (frames.size() > 3) text += ", ... " + frames.back().filename().string();
  return text;
}

}  // namespace

bool isFrameFileName(std::string_view name) {
  if (name.size() <= 10 || !name.starts_with("frame.") ||
      !(name.ends_with(".png") || name.ends_with(".exr")))
    return false;
  const std::string_view digits = name.substr(6, name.size() - 10);
  return !digits.empty() && digits.find_first_not_of("0123456789") == std::string_view::npos;
}

std::string chunkReportFileName(int first, int last, int step) {
  char name[96];
  if (first == last)
    std::snprintf(name, sizeof name, "report.%04d.json", first);
  else if (step == 1)
    std::snprintf(name, sizeof name, "report.%04d-%04d.json", first, last);
  else
    std::snprintf(name, sizeof name, "report.%04d-%04d-step%d.json", first, last, step);
  return name;
}

bool isChunkReportFileName(std::string_view name) {
  constexpr std::string_view kPrefix = "report.", kSuffix = ".json";
  if (!name.starts_with(kPrefix) || !name.ends_with(kSuffix)) return false;
  std::string_view rest =
      name.substr(kPrefix.size(), name.size() - kPrefix.size() - kSuffix.size());
  // digits ["-" digits ["-step" digits]]
  const auto digits = [&rest] {
    const std::size_t n = std::min(rest.find_first_not_of("0123456789"), rest.size());
    rest.remove_prefix(n);
    return n > 0;
  };
  if (!digits()) return false;
  if (rest.empty()) return true;
  if (!rest.starts_with("-")) return false;
  rest.remove_prefix(1);
  if (!digits()) return false;
  if (rest.empty()) return true;
  if (!rest.starts_with("-step")) return false;
  rest.remove_prefix(5);
  return digits() && rest.empty();
}

bool isReportFileName(std::string_view name) {
  return name == "report.json" || isChunkReportFileName(name);
}

FolderCheck checkOutputFolder(const fs::path& dir, const std::set<std::string>& willWrite,
                              const nlohmann::json& identity, bool overwrite) {
  FolderCheck check;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return check;
  std::vector<fs::path> others;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (isFrameFileName(name) && !willWrite.count(name)) others.push_back(entry.path());
  }
  std::sort(others.begin(), others.end());
  if (others.empty()) return check;
  if (recordedIdentity(dir) == identity) {
    check.kept = std::move(others);
    return check;
  }
  if (!overwrite)
    throw Error("-o " + dir.string() + ": the folder holds " + std::to_string(others.size()) +
                " frame(s) of another run that this run would not replace (" + listed(others) +
                "); pass --overwrite to remove them, or write to another folder");
  for (const fs::path& frame : others) {
    if (!fs::remove(frame, ec) && ec)
      throw Error("-o " + dir.string() + ": cannot remove " + frame.string() + ": " + ec.message(),
                  Error::Kind::Runtime);
  }
  check.removed = std::move(others);
  return check;
}

}  // namespace locshade::replay
