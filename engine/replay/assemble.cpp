#include "replay/assemble.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <system_error>

#include <nlohmann/json.hpp>

#include "error.h"
#include "io/atomic_file.h"
#include "io/finite_json.h"
#include "io/sha256.h"
#include "replay/export_mtoon.h"
#include "replay/output_folder.h"
#include "replay/report.h"

namespace locshade::replay {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

struct ChunkReport {
  fs::path path;
  json report;
  std::string name() const { return path.filename().string(); }
};

// report[key], refusing a report without it (a hand-edited or foreign file).
const json& field(const ChunkReport& chunk, const json& object, const char* key,
                  const char* where) {
  if (!object.is_object() || !object.contains(key))
    throw Error(chunk.path.string() + ": " + where + key +
                ": missing; not a chunk report of locshade-replay --chunk");
  return object[key];
}

// Every report.A-B.json in `dir`, parsed and checked for the fields the
// assemble step reads, in the order of their first frame.
std::vector<ChunkReport> readChunkReports(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw Error("assemble " + dir.string() + ": no such folder (the chunks' -o)");
  std::vector<ChunkReport> chunks;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec)) {
    if (!isChunkReportFileName(entry.path().filename().string())) continue;
    std::ifstream in(entry.path(), std::ios::binary);
    ChunkReport chunk{entry.path(), json::parse(in, nullptr, false)};
    if (chunk.report.is_discarded() || !chunk.report.is_object())
      throw Error(entry.path().string() + ": not JSON; not a chunk report of locshade-replay");
    const json& settings = field(chunk, chunk.report, "settings", "");
    if (!field(chunk, settings, "chunk", "settings.").is_boolean() || !settings["chunk"])
      throw Error(entry.path().string() +
                  ": settings.chunk: false; a report named by a range must be written by "
                  "--chunk");
    for (const char* key : {"identity", "locshade_version", "frame_count", "keyframes", "device",
                            "inputs", "views", "strokes", "totals", "warnings", "notes"})
      field(chunk, chunk.report, key, "");
    const json& frames = field(chunk, chunk.report, "frames", "");
    if (!frames.is_array() || frames.empty())
      throw Error(entry.path().string() + ": frames: expected the chunk's frame records");
    for (const json& frame : frames) {
      if (!field(chunk, frame, "frame", "frames[].").is_number_integer() ||
          !field(chunk, frame, "sha256", "frames[].").is_string())
        throw Error(entry.path().string() + ": frames[]: expected a frame number and a sha256");
    }
    chunks.push_back(std::move(chunk));
  }
  if (ec) throw Error("assemble " + dir.string() + ": cannot list: " + ec.message());
  if (chunks.empty()) {
    std::vector<std::string> frames;
    for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec))
      if (isFrameFileName(entry.path().filename().string()))
        frames.push_back(entry.path().filename().string());
    std::sort(frames.begin(), frames.end());
    const std::string held =
        frames.empty() ? ""
                       : " (its " + std::to_string(frames.size()) + " frame(s), " + frames.front() +
                             (frames.size() > 1 ? " to " + frames.back() : "") +
                             ", are in no chunk report: their chunk failed, was killed or is "
                             "still running)";
    throw Error("assemble " + dir.string() + ": no chunk report (report.A-B.json) in the folder" +
                held +
                "; render the chunks with locshade-replay LOG SCENE --frames A-B --chunk -o " +
                dir.string() + " first");
  }
  std::sort(chunks.begin(), chunks.end(), [](const ChunkReport& a, const ChunkReport& b) {
    const int fa = a.report["frames"][0]["frame"], fb = b.report["frames"][0]["frame"];
    return fa != fb ? fa < fb : a.name() < b.name();
  });
  return chunks;
}

std::string names(const std::vector<const ChunkReport*>& chunks) {
  std::string text;
  for (std::size_t i = 0; i < chunks.size() && i < 4; ++i)
    text += (i ? ", " : "") + chunks[i]->name();
  if (chunks.size() > 4) text += ", ... (" + std::to_string(chunks.size()) + " reports)";
  return text;
}

// What makes two chunks one shot: the report's identity and the tool's
// version (another version may render other pixels).
json shotKey(const ChunkReport& chunk) {
  return {{"identity", chunk.report["identity"]},
          {"locshade_version", chunk.report["locshade_version"]}};
}

// Refuses a folder whose chunk reports are of more than one shot.
void checkOneShot(const fs::path& dir, const std::vector<ChunkReport>& chunks) {
  std::vector<std::pair<json, std::vector<const ChunkReport*>>> shots;
  for (const ChunkReport& chunk : chunks) {
    const json key = shotKey(chunk);
    auto it =
        std::find_if(shots.begin(), shots.end(), [&](const auto& s) { return s.first == key; });
    if (it == shots.end())
      shots.push_back({key, {&chunk}});
    else
      it->second.push_back(&chunk);
  }
  if (shots.size() == 1) return;
  std::set<std::string> differ;
  const json& a = shots[0].first;
  for (std::size_t s = 1; s < shots.size(); ++s) {
    const json& b = shots[s].first;
    if (a["locshade_version"] != b["locshade_version"]) differ.insert("locshade_version");
    for (const auto& [key, value] : a["identity"].items())
      if (!b["identity"].contains(key) || b["identity"][key] != value) differ.insert(key);
  }
  std::string groups, what;
  for (std::size_t s = 0; s < shots.size(); ++s)
    groups += (s ? "; " : "") + std::string("[") + names(shots[s].second) + "]";
  for (const std::string& key : differ) what += (what.empty() ? "" : ", ") + key;
  throw Error("assemble " + dir.string() + ": the folder holds chunk reports of " +
              std::to_string(shots.size()) + " different shots: " + groups + " (they differ in " +
              what +
              "); one folder holds one shot: remove the other shot's reports and frames, or "
              "render each shot into its own folder");
}

// "frame.0008.png to frame.0011.png, frame.0014.png" for runs of consecutive
// positions in the shot's frame list.
std::string frameRuns(const std::vector<std::size_t>& positions, const std::vector<int>& wanted,
                      ImageFormat format) {
  std::string text;
  std::size_t runs = 0;
  for (std::size_t i = 0; i < positions.size();) {
    std::size_t j = i;
    while (j + 1 < positions.size() && positions[j + 1] == positions[j] + 1) ++j;
    if (++runs > 8) {
      text += ", ...";
      break;
    }
    text += (text.empty() ? "" : ", ") + frameFileName(wanted[positions[i]], format);
    if (j > i) text += " to " + frameFileName(wanted[positions[j]], format);
    i = j + 1;
  }
  return text + " (" + std::to_string(positions.size()) + " frame" +
         (positions.size() == 1 ? ")" : "s)");
}

// Where each frame of the shot comes from.
struct FrameSource {
  const ChunkReport* chunk = nullptr;
  const json* record = nullptr;  // its entry in the chunk's frames[]
};

// Checks every frame of `wanted` against the chunk reports; refuses naming
// the frames that are missing, unreported or foreign.
std::vector<FrameSource> checkFrames(const fs::path& dir, const std::vector<ChunkReport>& chunks,
                                     const std::vector<int>& wanted, ImageFormat format) {
  std::map<int, std::vector<FrameSource>> recorded;
  for (const ChunkReport& chunk : chunks)
    for (const json& frame : chunk.report["frames"])
      recorded[frame["frame"].get<int>()].push_back({&chunk, &frame});

  std::vector<FrameSource> sources(wanted.size());
  std::vector<std::size_t> missing, unreported, foreign;
  std::string foreignDetail;
  for (std::size_t i = 0; i < wanted.size(); ++i) {
    const fs::path path = dir / frameFileName(wanted[i], format);
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) {
      missing.push_back(i);
      continue;
    }
    const auto it = recorded.find(wanted[i]);
    if (it == recorded.end()) {
      unreported.push_back(i);
      continue;
    }
    const std::string sha = io::sha256File(path);
    const auto match =
        std::find_if(it->second.begin(), it->second.end(),
                     [&](const FrameSource& s) { return (*s.record)["sha256"] == sha; });
    if (match != it->second.end()) {
      sources[i] = *match;
      continue;
    }
    foreign.push_back(i);
    if (foreign.size() <= 3) {
      std::vector<const ChunkReport*> by;
      for (const FrameSource& s : it->second) by.push_back(s.chunk);
      foreignDetail += "; " + path.filename().string() + " has SHA-256 " + sha.substr(0, 12) +
                       "..., " + names(by) + " recorded " +
                       (*it->second[0].record)["sha256"].get<std::string>().substr(0, 12) + "...";
    }
  }
  if (missing.empty() && unreported.empty() && foreign.empty()) return sources;
  std::string message = "assemble " + dir.string() + ": " +
                        std::to_string(missing.size() + unreported.size() + foreign.size()) +
                        " of " + std::to_string(wanted.size()) +
                        " frames cannot be assembled (nothing written):";
  if (!missing.empty())
    message += "\n  missing: " + frameRuns(missing, wanted, format) +
               "; rerun the chunk(s) that render them";
  if (!unreported.empty())
    message += "\n  in no chunk report: " + frameRuns(unreported, wanted, format) +
               "; the chunk that writes them failed, was killed or is still running: rerun it";
  if (!foreign.empty())
    message += "\n  foreign: " + frameRuns(foreign, wanted, format) +
               "; not the file its chunk wrote (another run wrote it since" + foreignDetail +
               "): rerun the chunk(s) that render them";
  throw Error(message);
}

// A stroke record without its timings (which differ run to run).
json withoutTimings(json stroke) {
  stroke.erase("ms");
  return stroke;
}

void warn(const AssembleOptions& options, AssembleResult& result, const std::string& message) {
  if (options.strict) throw Error(message + " (--strict makes every warning an error)");
  result.warnings.push_back(message);
  if (options.onWarning) options.onWarning(message);
}

// Chunks that computed the edits differently (another CPU generation or
// device) may give frames that differ in the last bits: say so.
void compareChunks(const std::vector<const ChunkReport*>& used, const AssembleOptions& options,
                   AssembleResult& result) {
  const ChunkReport& first = *used.front();
  std::set<std::string> devices;
  for (const ChunkReport* chunk : used) {
    devices.insert(chunk->report["device"].value("name", std::string()));
    const json& a = first.report["strokes"];
    const json& b = chunk->report["strokes"];
    for (std::size_t i = 0; i < std::max(a.size(), b.size()); ++i) {
      if (i < a.size() && i < b.size() && withoutTimings(a[i]) == withoutTimings(b[i])) continue;
      warn(options, result,
           chunk->name() + ": strokes[" + std::to_string(i) + "] differs from " + first.name() +
               "'s (timings aside): its worker computed the edit differently (another CPU or "
               "device?), so its frames may differ from the others' in the last bits");
      break;
    }
  }
  if (devices.size() > 1) {
    std::string list;
    for (const std::string& d : devices) list += (list.empty() ? "" : "; ") + d;
    warn(options, result,
         "the chunks rendered on " + std::to_string(devices.size()) + " devices (" + list +
             "): frames of different devices can differ in the last bits");
  }
}

ImageFormat formatOf(const json& identity) {
  return identity.value("format", std::string("png")) == "exr" ? ImageFormat::Exr
                                                               : ImageFormat::Png;
}

// `given` or the path the chunk recorded; it must exist here and have the
// SHA-256 the chunks' identity records.
fs::path checkedInput(const std::optional<fs::path>& given, const ChunkReport& first,
                      const char* option, const char* input) {
  const fs::path path = given ? *given : fs::path(first.report["inputs"].value(input, ""));
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw Error(std::string(option) + ": " + path.string() +
                (given ? ": no such file"
                       : ": no such file here (the path " + first.name() + " records); pass " +
                             option + " as this machine sees it"));
  const std::string want = first.report["identity"].value(std::string(input) + "_sha256", "");
  const std::string have = io::sha256File(path);
  if (have != want)
    throw Error(std::string(option) + ": " + path.string() + " has SHA-256 " + have + ", the " +
                input + " the chunks rendered (" + first.name() + ") has " + want +
                "; the export must be of the same shot");
  return path;
}

// The edited scene, written once: the strokes replayed with the settings that
// change them (size: screen samples; up: the default camera; the edit
// settings), no frames, no report.
ReplayResult exportOnce(const AssembleOptions& options, const ChunkReport& first) {
  const json& identity = first.report["identity"];
  ReplayOptions o;
  o.strokes = checkedInput(options.strokes, first, "--strokes", "strokes");
  o.scene = checkedInput(options.scene, first, "--scene", "scene");
  o.outDir = options.dir;
  o.width = identity.value("width", 1280u);
  o.height = identity.value("height", 720u);
  o.up = identity.value("up", std::string("y")) == "z" ? render::UpAxis::Z : render::UpAxis::Y;
  o.editor.cpuReference = identity.value("cpu_reference", false);
  o.editor.skipNoopStrokes = identity.value("skip_noop_strokes", false);
  o.exportPath = options.exportPath;
  o.mtoon = options.mtoon;
  o.device = options.device;
  o.validation = options.validation;
  o.strict = options.strict;
  o.onWarning = options.onWarning;
  o.writeFrames = false;
  o.writeReport = false;
  return runReplay(o);
}

// views[] over the shot's frames, merged as one run records them: a range
// grows while frames are consecutive with the same camera and lights.
json mergedViews(const std::vector<int>& wanted, const std::vector<FrameSource>& sources) {
  json views = json::array();
  for (std::size_t i = 0; i < wanted.size(); ++i) {
    const int f = wanted[i];
    const json* view = nullptr;
    for (const json& v : sources[i].chunk->report["views"])
      if (v["frames"][0] <= f && f <= v["frames"][1]) view = &v;
    if (!view) continue;
    if (!views.empty() && views.back()["frames"][1] == f - 1 &&
        views.back()["camera"] == (*view)["camera"] &&
        views.back()["lights"] == (*view)["lights"]) {
      views.back()["frames"][1] = f;
      continue;
    }
    json v = *view;
    v["frames"] = {f, f};
    views.push_back(std::move(v));
  }
  return views;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

json unionOf(const std::vector<const ChunkReport*>& used, const char* key,
             const std::vector<std::string>& more) {
  std::vector<std::string> all;
  for (const ChunkReport* chunk : used)
    for (const json& item : chunk->report[key]) all.push_back(item.get<std::string>());
  all.insert(all.end(), more.begin(), more.end());
  std::vector<std::string> once;
  for (const std::string& s : all)
    if (std::find(once.begin(), once.end(), s) == once.end()) once.push_back(s);
  return once;
}

struct Merge {
  const AssembleOptions& options;
  const std::vector<int>& wanted;
  const std::vector<FrameSource>& sources;
  const std::vector<const ChunkReport*>& used;
  const AssembleResult& result;
  fs::path reportPath;
};

json chunkJson(const ChunkReport& chunk, std::size_t framesUsed) {
  const json& totals = chunk.report["totals"];
  json out = {
      {"report", chunk.name()},           {"frames", chunk.report["settings"].value("frames", "")},
      {"frames_used", framesUsed},        {"locshade_version", chunk.report["locshade_version"]},
      {"device", chunk.report["device"]}, {"totals", json::object()}};
  for (const char* key : {"load_ms", "strokes_ms", "frames_ms", "total_ms"})
    out["totals"][key] = totals.value(key, 0.0);
  return out;
}

// DIR/report.json: one run's report of the whole shot, from the chunks'.
std::string mergedReport(const Merge& m) {
  const ChunkReport& first = *m.used.front();
  const ImageFormat format = formatOf(first.report["identity"]);
  json report = first.report;  // the shape, device, inputs and identity of one run
  json& settings = report["settings"];
  settings["out"] = m.options.dir.string();
  settings["frames"] = describeFrames(m.options.frames);
  settings["chunk"] = false;
  settings["export"] = m.options.exportPath ? json(m.options.exportPath->string()) : json(nullptr);
  settings["bake"] = m.options.mtoon ? json("mtoon") : json(nullptr);
  settings["bake_frame"] = m.options.mtoon ? json(m.options.mtoon->frame) : json(nullptr);

  json frames = json::array(), files = json::array();
  std::vector<double> renderMs, writeMs;
  std::size_t reused = 0;
  for (std::size_t i = 0; i < m.wanted.size(); ++i) {
    const json& record = *m.sources[i].record;
    frames.push_back(record);
    renderMs.push_back(record["ms"].value("render", 0.0));
    writeMs.push_back(record["ms"].value("write", 0.0));
    if (record.value("reused", false)) ++reused;
    files.push_back((m.options.dir / frameFileName(m.wanted[i], format)).string());
  }
  for (const fs::path& f : m.result.outputs) files.push_back(f.string());
  files.push_back(m.reportPath.string());
  report["frames"] = frames;
  report["files"] = files;
  report["views"] = mergedViews(m.wanted, m.sources);
  std::vector<std::string> notes, warnings = m.result.warnings;
  if (m.result.exportRun) {
    notes = m.result.exportRun->notes;
    warnings.insert(warnings.end(), m.result.exportRun->warnings.begin(),
                    m.result.exportRun->warnings.end());
  }
  report["warnings"] = unionOf(m.used, "warnings", warnings);
  report["notes"] = unionOf(m.used, "notes", notes);
  report["mtoon"] = m.result.exportRun && m.result.exportRun->mtoon
                        ? mtoonReportJson(*m.result.exportRun->mtoon)
                        : json(nullptr);
  report["other_frames_kept"] = json::array();
  report["other_frames_removed"] = json::array();

  json chunks = json::array();
  double load = 0, strokes = 0, framesMs = 0, total = 0;
  for (const AssembledChunk& c : m.result.chunks) {
    const auto it = std::find_if(m.used.begin(), m.used.end(),
                                 [&](const ChunkReport* r) { return r->path == c.report; });
    const json& t = (*it)->report["totals"];
    load += t.value("load_ms", 0.0);
    strokes += t.value("strokes_ms", 0.0);
    framesMs += t.value("frames_ms", 0.0);
    total += t.value("total_ms", 0.0);
    chunks.push_back(chunkJson(**it, c.framesUsed));
  }
  report["chunks"] = chunks;
  report["totals"] = {{"load_ms", load},
                      {"strokes_ms", strokes},
                      {"frames_ms", framesMs},
                      {"total_ms", total},
                      {"frames", m.wanted.size()},
                      {"frames_reused", reused},
                      {"median_frame_render_ms", median(renderMs)},
                      {"median_frame_write_ms", median(writeMs)}};
  report["assembled"] = {{"chunks", m.result.chunks.size()},
                         {"verify_ms", m.result.verifyMs},
                         {"export_ms", m.result.exportMs}};
  report["clocks"]["totals (assembled)"] =
      "load_ms, strokes_ms, frames_ms, total_ms: sums over the chunks (the farm's time; "
      "chunks[].totals has each); assembled: the assemble step's own";
  io::requireFiniteJson(report, "assemble: report.json");
  return report.dump(2) + "\n";
}

}  // namespace

AssembleResult assemble(const AssembleOptions& options) {
  const auto start = Clock::now();
  AssembleResult result;
  if (options.mtoon && !options.exportPath)
    throw Error("--bake mtoon: needs --export PATH.glb (the bake writes the exported scene)");

  // Everything that can be refused is checked before anything is written.
  const std::vector<ChunkReport> chunks = readChunkReports(options.dir);
  checkOneShot(options.dir, chunks);
  const json& shot = chunks.front().report;
  const ImageFormat format = formatOf(shot["identity"]);
  const std::vector<int> wanted = selectFrames(options.frames, shot["frame_count"].get<int>(),
                                               shot["keyframes"].get<std::vector<int>>());
  if (wanted.empty())
    throw Error("--frames: " + describeFrames(options.frames) + " selects no frame of the shot");
  const std::vector<FrameSource> sources = checkFrames(options.dir, chunks, wanted, format);

  std::vector<const ChunkReport*> used;
  for (const FrameSource& s : sources) {
    if (std::find(used.begin(), used.end(), s.chunk) == used.end()) used.push_back(s.chunk);
  }
  for (const ChunkReport* chunk : used) {
    AssembledChunk c{chunk->path, chunk->report["settings"].value("frames", ""), 0,
                     chunk->report["device"].value("name", ""),
                     chunk->report["totals"].value("total_ms", 0.0)};
    c.framesUsed = static_cast<std::size_t>(std::count_if(
        sources.begin(), sources.end(), [&](const FrameSource& s) { return s.chunk == chunk; }));
    result.chunks.push_back(std::move(c));
  }
  result.frames = wanted.size();
  compareChunks(used, options, result);
  result.verifyMs = msSince(start);

  if (options.exportPath) {
    const auto exportStart = Clock::now();
    result.exportRun = exportOnce(options, *used.front());
    for (std::size_t i = 0; i < result.exportRun->strokes.size(); ++i) {
      const json& recorded = used.front()->report["strokes"];
      if (i < recorded.size() &&
          withoutTimings(strokeJson(result.exportRun->strokes[i])) == withoutTimings(recorded[i]))
        continue;
      warn(options, result,
           "--export: strokes[" + std::to_string(i) + "] replayed here differs from " +
               used.front()->name() +
               "'s (timings aside): this machine computes the edit differently (another CPU or "
               "device?)");
      break;
    }
    result.outputs = result.exportRun->outputs;
    result.exportMs = msSince(exportStart);
  }

  const fs::path reportPath = options.dir / "report.json";
  io::writeFileAtomically(reportPath,
                          mergedReport({options, wanted, sources, used, result, reportPath}));
  result.outputs.push_back(reportPath);
  // Every chunk has finished (the farm runs this step after them): what is
  // left of a killed chunk's writes can go.
  result.temporariesRemoved = io::removeStaleTemporaries(options.dir, [](std::string_view name) {
    return isReportFileName(name) || isFrameFileName(name);
  });
  result.totalMs = msSince(start);
  return result;
}

}  // namespace locshade::replay
