#include "compare/shots.h"

#include <algorithm>
#include <fstream>
#include <set>
#include <system_error>

#include "error.h"
#include "replay/output_folder.h"

namespace locshade::compare {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Deeper trees than this are not searched for shots (and a report.json is
// never deeper in a studio's layout: show / sequence / shot / classes).
constexpr int kMaxDepth = 6;
// report.json is a few objects deep; a forged one nested far deeper is
// refused while parsing (nlohmann copies deep values recursively).
constexpr int kMaxJsonDepth = 64;

json parseReport(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string() + ": cannot be read");
  const auto limit = [](int depth, json::parse_event_t, json&) { return depth <= kMaxJsonDepth; };
  json report = json::parse(in, limit, false);
  if (report.is_discarded())
    throw Error(path.string() + ": not valid JSON (or nested deeper than " +
                std::to_string(kMaxJsonDepth) + ")");
  if (!report.is_object()) throw Error(path.string() + ": expected a JSON object");
  return report;
}

const json& field(const json& object, const char* key, const fs::path& file,
                  const std::string& where) {
  const auto it = object.find(key);
  if (it == object.end())
    throw Error(file.string() + ": " + where + key +
                " is missing (is this a locshade-replay report.json?)");
  return *it;
}

std::string text(const json& object, const char* key, const fs::path& file,
                 const std::string& where) {
  const json& v = field(object, key, file, where);
  if (!v.is_string())
    throw Error(file.string() + ": " + where + key + ": expected a string, got " + v.dump());
  return v.get<std::string>();
}

const json& object(const json& parent, const char* key, const fs::path& file) {
  const json& v = field(parent, key, file, "");
  if (!v.is_object()) throw Error(file.string() + ": " + key + ": expected an object");
  return v;
}

std::uint32_t size(const json& identity, const char* key, const fs::path& file) {
  const json& v = field(identity, key, file, "identity.");
  if (!v.is_number_unsigned() || v.get<std::uint64_t>() == 0 || v.get<std::uint64_t>() > 65536)
    throw Error(file.string() + ": identity." + key + ": expected a size in pixels, got " +
                v.dump());
  return v.get<std::uint32_t>();
}

// The frame number of a name isFrameFileName accepts ("frame.0042.png").
int frameNumber(const std::string& name) {
  const std::string digits = name.substr(6, name.size() - 10);
  if (digits.size() > 9) return -1;
  return std::stoi(digits);
}

std::map<int, fs::path> listFrames(const fs::path& dir) {
  std::map<int, fs::path> frames;
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (!replay::isFrameFileName(name) || !entry.is_regular_file()) continue;
    const int frame = frameNumber(name);
    if (frame < 0) throw Error(entry.path().string() + ": frame number out of range");
    if (!frames.emplace(frame, entry.path()).second)
      throw Error(dir.string() + ": two files for frame " + std::to_string(frame) + ": " +
                  frames[frame].filename().string() + " and " + name);
  }
  if (ec) throw Error("cannot list " + dir.string() + ": " + ec.message(), Error::Kind::Runtime);
  return frames;
}

// Folders at and below root holding a report.json, as paths relative to
// root, sorted. Symbolic links to folders are not followed (no loops, and
// a tree's shots are its own).
std::vector<fs::path> shotFolders(const fs::path& root) {
  std::vector<fs::path> found;
  std::vector<std::pair<fs::path, int>> pending{{fs::path("."), 0}};
  while (!pending.empty()) {
    const auto [relative, depth] = pending.back();
    pending.pop_back();
    const fs::path dir = relative == "." ? root : root / relative;
    if (fs::is_regular_file(dir / "report.json")) found.push_back(relative);
    if (depth == kMaxDepth) continue;
    std::error_code ec;
    for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec)) {
      const std::string name = entry.path().filename().string();
      if (name.starts_with(".") || entry.is_symlink() || !entry.is_directory()) continue;
      pending.emplace_back(relative == "." ? fs::path(name) : relative / name, depth + 1);
    }
    if (ec) throw Error("cannot list " + dir.string() + ": " + ec.message(), Error::Kind::Runtime);
  }
  std::sort(found.begin(), found.end());
  return found;
}

bool isClassesOf(const fs::path& relative, const std::map<fs::path, FrameFolder>& folders) {
  if (relative.filename() != "classes") return false;
  const fs::path parent = relative.has_parent_path() ? relative.parent_path() : fs::path(".");
  const auto it = folders.find(parent);
  return it != folders.end() && it->second.view != "classes";
}

// Every replay output folder under root by its relative path, the classes
// subfolders attached to their shots.
struct Tree {
  std::map<fs::path, FrameFolder> shots;
  std::map<fs::path, FrameFolder> classes;  // by the shot's relative path
};

Tree readTree(const fs::path& root) {
  std::map<fs::path, FrameFolder> folders;
  for (const fs::path& relative : shotFolders(root))
    folders.emplace(relative, readFrameFolder(relative == "." ? root : root / relative));
  Tree tree;
  for (auto& [relative, folder] : folders) {
    if (folder.view == "classes" && isClassesOf(relative, folders)) {
      const fs::path parent = relative.has_parent_path() ? relative.parent_path() : fs::path(".");
      tree.classes.emplace(parent, folder);
    } else {
      tree.shots.emplace(relative, folder);
    }
  }
  return tree;
}

std::string frameList(const std::vector<int>& frames) {
  std::string out;
  for (std::size_t i = 0; i < frames.size() && i < 8; ++i)
    out += (i ? ", " : "") + std::to_string(frames[i]);
  if (frames.size() > 8) out += ", ... (" + std::to_string(frames.size()) + " in all)";
  return out;
}

// Frames in `a` and not in `b`.
std::vector<int> framesNotIn(const FrameFolder& a, const FrameFolder& b) {
  std::vector<int> out;
  for (const auto& [frame, path] : a.frames)
    if (!b.frames.count(frame)) out.push_back(frame);
  return out;
}

std::string between(const FrameFolder& golden, const FrameFolder& run) {
  return "goldens " + golden.dir.string() + " and run " + run.dir.string();
}

// Same shot, same settings, same frames, PNG: or throws naming what differs.
void checkPair(const FrameFolder& golden, const FrameFolder& run) {
  const std::string goldenLog = fs::path(golden.strokes).filename().string();
  const std::string runLog = fs::path(run.strokes).filename().string();
  if (goldenLog != runLog)
    throw Error(between(golden, run) + " are of different shots: the goldens replay " + goldenLog +
                ", the run " + runLog + " (compare a run with the goldens of its own log)");
  std::vector<std::string> differences;
  if (golden.width != run.width || golden.height != run.height)
    differences.push_back("size " + std::to_string(golden.width) + "x" +
                          std::to_string(golden.height) + " against " + std::to_string(run.width) +
                          "x" + std::to_string(run.height));
  for (const char* key :
       {"view", "format", "background", "up", "cpu_reference", "skip_noop_strokes"}) {
    const json g = golden.identity.value(key, json()), r = run.identity.value(key, json());
    if (g != r) differences.push_back(std::string(key) + " " + g.dump() + " against " + r.dump());
  }
  if (!differences.empty()) {
    std::string list;
    for (const std::string& d : differences) list += (list.empty() ? "" : "; ") + d;
    throw Error(between(golden, run) + " were rendered with different settings: " + list +
                " (replay with the goldens' settings, report.json \"settings\")");
  }
  if (golden.format != "png")
    throw Error(golden.dir.string() + ": compare reads PNG frames; these are " + golden.format +
                " (make goldens with --format png)");
  const std::vector<int> missing = framesNotIn(golden, run), foreign = framesNotIn(run, golden);
  if (!missing.empty())
    throw Error(between(golden, run) + ": the run has no frame " + frameList(missing) +
                " of the goldens (replay with the goldens' --frames, report.json \"settings\")");
  if (!foreign.empty())
    throw Error(between(golden, run) + ": the run has frame " + frameList(foreign) +
                " that the goldens do not (foreign frames: render only the goldens' frames, or "
                "update the goldens, docs/ci.md)");
  if (golden.frames.empty())
    throw Error(golden.dir.string() + ": no frame files (frame.NNNN.png) beside report.json");
}

std::string shotName(const fs::path& relative, const fs::path& goldenRoot) {
  if (relative != ".") return relative.generic_string();
  const fs::path absolute = fs::absolute(goldenRoot).lexically_normal();
  const std::string name =
      (absolute.has_filename() ? absolute : absolute.parent_path()).filename().string();
  return name.empty() ? "goldens" : name;
}

}  // namespace

std::string FrameFolder::deviceText() const {
  return deviceName + ", " + driver + " " + driverInfo;
}

FrameFolder readFrameFolder(const fs::path& dir) {
  const fs::path file = dir / "report.json";
  const json report = parseReport(file);
  FrameFolder f;
  f.dir = dir;
  const json& device = object(report, "device", file);
  f.deviceName = text(device, "name", file, "device.");
  f.driver = text(device, "driver", file, "device.");
  f.driverInfo = text(device, "driver_info", file, "device.");
  const json& inputs = object(report, "inputs", file);
  f.strokes = text(inputs, "strokes", file, "inputs.");
  f.scene = text(inputs, "scene", file, "inputs.");
  f.strokesSha256 = text(inputs, "strokes_sha256", file, "inputs.");
  f.sceneSha256 = text(inputs, "scene_sha256", file, "inputs.");
  f.identity = object(report, "identity", file);
  f.width = size(f.identity, "width", file);
  f.height = size(f.identity, "height", file);
  f.view = text(f.identity, "view", file, "identity.");
  f.format = text(f.identity, "format", file, "identity.");
  f.background = text(f.identity, "background", file, "identity.");
  const auto totals = report.find("totals");
  if (totals != report.end() && totals->is_object() && totals->contains("total_ms") &&
      (*totals)["total_ms"].is_number())
    f.replayMs = (*totals)["total_ms"].get<double>();
  f.frames = listFrames(dir);
  return f;
}

std::vector<Shot> pairShots(const fs::path& goldenRoot, const fs::path& runRoot,
                            bool requireClasses) {
  if (!fs::is_directory(goldenRoot)) throw Error(goldenRoot.string() + ": no such folder");
  if (!fs::is_directory(runRoot)) throw Error(runRoot.string() + ": no such folder");
  const Tree goldens = readTree(goldenRoot), runs = readTree(runRoot);
  if (goldens.shots.empty())
    throw Error(goldenRoot.string() +
                ": no report.json in it or below: expected the output folder of a replay "
                "(locshade-replay LOG SCENE -o DIR) or a tree of them");
  std::vector<Shot> shots;
  for (const auto& [relative, golden] : goldens.shots) {
    const auto run = runs.shots.find(relative);
    if (run == runs.shots.end())
      throw Error(golden.dir.string() + ": the run has no such shot (no " +
                  (runRoot / relative / "report.json").lexically_normal().string() +
                  "): replay its log into that folder");
    checkPair(golden, run->second);
    Shot shot;
    shot.relative = relative;
    shot.name = shotName(relative, goldenRoot);
    shot.golden = golden;
    shot.run = run->second;
    const auto goldenClasses = goldens.classes.find(relative);
    const auto runClasses = runs.classes.find(relative);
    if (goldenClasses != goldens.classes.end()) {
      if (runClasses == runs.classes.end())
        throw Error(goldenClasses->second.dir.string() +
                    ": the goldens keep --view classes frames, the run has none (replay with "
                    "--view classes into " +
                    (run->second.dir / "classes").string() + ")");
      checkPair(goldenClasses->second, runClasses->second);
      const std::vector<int> extra = framesNotIn(goldenClasses->second, golden);
      if (!extra.empty())
        throw Error(goldenClasses->second.dir.string() + ": classes of frame " + frameList(extra) +
                    " that " + golden.dir.string() + " does not have");
      shot.goldenClasses = goldenClasses->second;
      shot.runClasses = runClasses->second;
    } else if (requireClasses) {
      throw Error(golden.dir.string() +
                  ": --classes: the goldens keep no --view classes frames "
                  "(make them with locshade-replay LOG SCENE --view classes -o " +
                  (golden.dir / "classes").string() + ")");
    } else if (runClasses != runs.classes.end()) {
      shot.notes.push_back(runClasses->second.dir.string() +
                           ": not compared (the goldens keep no classes for this shot)");
    }
    shots.push_back(std::move(shot));
  }
  // Run shots the goldens lack, once every golden shot has its run (a run
  // whose toon replay is missing shows as its classes folder alone here).
  for (const auto& [relative, run] : runs.shots)
    if (!goldens.shots.count(relative))
      throw Error(run.dir.string() + ": a shot with no goldens (no " +
                  (goldenRoot / relative / "report.json").lexically_normal().string() +
                  "): make its goldens (docs/ci.md) or render it elsewhere");
  return shots;
}

}  // namespace locshade::compare
