#include "compare/reports.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>

#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "replay/version.h"

namespace locshade::compare {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string seconds(double ms) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", ms / 1000.0);
  return text;
}

// Length of the UTF-8 sequence starting at s[i] that XML 1.0 can hold, or 0.
std::size_t validUtf8(std::string_view s, std::size_t i) {
  const auto c = static_cast<unsigned char>(s[i]);
  if (c < 0x80) return (c >= 0x20 || c == '\t' || c == '\n' || c == '\r') ? 1 : 0;
  const std::size_t n = c >= 0xF0 && c <= 0xF4 ? 4 : c >= 0xE0 ? 3 : c >= 0xC2 && c < 0xE0 ? 2 : 0;
  if (n == 0 || i + n > s.size()) return 0;
  std::uint32_t cp = c & (n == 2 ? 0x1F : n == 3 ? 0x0F : 0x07);
  for (std::size_t k = 1; k < n; ++k) {
    const auto b = static_cast<unsigned char>(s[i + k]);
    if ((b & 0xC0) != 0x80) return 0;
    cp = cp << 6 | (b & 0x3F);
  }
  const bool overlong = (n == 3 && cp < 0x800) || (n == 4 && cp < 0x10000);
  const bool surrogate = cp >= 0xD800 && cp <= 0xDFFF;
  if (overlong || surrogate || cp > 0x10FFFF || cp == 0xFFFE || cp == 0xFFFF) return 0;
  return n;
}

std::string attachmentPath(const fs::path& diff, const CompareOptions& o) {
  const fs::path absolute = fs::absolute(diff).lexically_normal();
  if (!o.attachmentBase) return absolute.string();
  return absolute.lexically_relative(fs::absolute(*o.attachmentBase).lexically_normal()).string();
}

std::string shotSuffix(const ShotResult& s) {
  if (s.strokesChanged && s.sceneChanged) return " (after the stroke log and the scene changed)";
  if (s.strokesChanged) return " (after the stroke log changed)";
  if (s.sceneChanged) return " (after the scene changed)";
  return "";
}

std::string frameName(int frame) {
  char text[24];
  std::snprintf(text, sizeof text, "frame %04d", frame);
  return text;
}

json thresholdsJson(const Thresholds& t) {
  return {{"tolerance", t.tolerance},
          {"max_beyond_share", t.maxBeyondShare},
          {"max_class_share", t.maxClassShare}};
}

std::string withThousands(std::uint64_t n) {
  std::string digits = std::to_string(n), out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return out;
}

std::string relativeToOut(const fs::path& file, const CompareOptions& o) {
  return file.lexically_relative(o.out).generic_string();
}

json classesJson(const FrameResult& f) {
  if (!f.classes) return nullptr;
  const ClassMeasures& c = *f.classes;
  if (f.classesIdentical) return {{"identical", true}, {"changed_share", 0.0}};
  return {{"identical", false},      {"covered_pixels", c.covered},  {"changed_share", c.share()},
          {"coverage", c.coverage},  {"shade_to_lit", c.shadeToLit}, {"lit_to_shade", c.litToShade},
          {"highlight", c.highlight}};
}

json frameJson(const FrameResult& f, const ShotResult& s, const CompareOptions& o) {
  const double psnr = f.pixels.psnr();
  return {{"frame", f.frame},
          {"passed", f.verdict.pass},
          {"identical", f.identical},
          {"golden", f.golden.string()},
          {"run", f.run.string()},
          {"covered_pixels", f.identical ? json(nullptr) : json(f.pixels.covered)},
          {"max_channel_difference", f.pixels.maxDifference},
          {"share_beyond_tolerance", f.pixels.shareBeyond(s.thresholds.tolerance)},
          {"psnr_db", std::isfinite(psnr) ? json(psnr) : json(nullptr)},
          {"classes", classesJson(f)},
          {"reasons", f.verdict.reasons},
          {"diff_image", f.diffImage.empty() ? json(nullptr) : json(relativeToOut(f.diffImage, o))},
          {"ms", f.ms}};
}

}  // namespace

std::string xmlEscape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = validUtf8(text, i);
    if (n == 0) {
      out += '?';
      ++i;
      continue;
    }
    if (n == 1) {
      switch (text[i]) {
        case '&':
          out += "&amp;";
          break;
        case '<':
          out += "&lt;";
          break;
        case '>':
          out += "&gt;";
          break;
        case '"':
          out += "&quot;";
          break;
        case '\'':
          out += "&apos;";
          break;
        default:
          out += text[i];
      }
    } else {
      out.append(text.substr(i, n));
    }
    i += n;
  }
  return out;
}

std::string measuresLine(const FrameResult& f, const Thresholds& t) {
  if (f.identical && (!f.classes || f.classesIdentical)) return "identical files";
  std::string line;
  if (f.classes) {
    const ClassMeasures& c = *f.classes;
    if (f.classesIdentical) {
      line = "classes identical";
    } else {
      const auto share = [&](std::uint64_t n) {
        return percent(c.covered ? double(n) / double(c.covered) : 0.0);
      };
      line = percent(c.share()) + " of covered pixels changed class (shade to lit " +
             share(c.shadeToLit) + ", lit to shade " + share(c.litToShade) + ", highlight " +
             share(c.highlight) + ", silhouette " + share(c.coverage) + ")";
    }
  }
  if (!f.identical || !f.classes) {
    if (!line.empty()) line += "; ";
    if (f.identical) {
      line += "image files identical";
    } else {
      char psnr[32] = "inf";
      if (std::isfinite(f.pixels.psnr())) std::snprintf(psnr, sizeof psnr, "%.1f", f.pixels.psnr());
      line += percent(f.pixels.shareBeyond(t.tolerance)) + " beyond " +
              std::to_string(t.tolerance) + "/255, largest difference " +
              std::to_string(f.pixels.maxDifference) + "/255, PSNR " + psnr + " dB, of " +
              withThousands(f.pixels.covered) + " covered pixels";
    }
  } else {
    line += "; image files identical";
  }
  return line;
}

std::string junitXml(const CompareResult& r, const CompareOptions& o) {
  std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x += "<testsuites name=\"locshade-replay compare\" tests=\"" + std::to_string(r.frames()) +
       "\" failures=\"" + std::to_string(r.failed()) + "\" errors=\"0\" time=\"" + seconds(r.ms) +
       "\">\n";
  const std::time_t now = std::time(nullptr);
  char timestamp[32];
  std::strftime(timestamp, sizeof timestamp, "%Y-%m-%dT%H:%M:%S", std::gmtime(&now));
  for (const ShotResult& s : r.shots) {
    double ms = 0.0;
    for (const FrameResult& f : s.frames) ms += f.ms;
    x += "  <testsuite name=\"" + xmlEscape(s.name) + "\" tests=\"" +
         std::to_string(s.frames.size()) + "\" failures=\"" + std::to_string(s.failed()) +
         "\" errors=\"0\" skipped=\"0\" time=\"" + seconds(ms) + "\" timestamp=\"" + timestamp +
         "\">\n    <properties>\n";
    const auto property = [&](const std::string& name, const std::string& value) {
      x +=
          "      <property name=\"" + xmlEscape(name) + "\" value=\"" + xmlEscape(value) + "\"/>\n";
    };
    property("goldens", s.goldenDir.string());
    property("run", s.runDir.string());
    property("golden_device", s.goldenDevice);
    property("run_device", s.runDevice);
    property("thresholds", std::string(s.driverDiffers ? "cross-driver" : "same-driver") +
                               ": tolerance " + std::to_string(s.thresholds.tolerance) +
                               "/255, beyond it at most " + percent(s.thresholds.maxBeyondShare) +
                               ", class changes at most " + percent(s.thresholds.maxClassShare));
    property("strokes_changed", s.strokesChanged ? "true" : "false");
    property("scene_changed", s.sceneChanged ? "true" : "false");
    for (const std::string& note : s.notes) property("note", note);
    x += "    </properties>\n";
    const std::string classname = "locshade.compare." + s.name;
    for (const FrameResult& f : s.frames) {
      x += "    <testcase classname=\"" + xmlEscape(classname) + "\" name=\"" + frameName(f.frame) +
           "\" time=\"" + seconds(f.ms) + "\">\n";
      const std::string line = measuresLine(f, s.thresholds);
      if (!f.verdict.pass) {
        std::string message;
        for (const std::string& reason : f.verdict.reasons)
          message += (message.empty() ? "" : "; ") + reason;
        x += "      <failure type=\"image-diff\" message=\"" + xmlEscape(message + shotSuffix(s)) +
             "\">" +
             xmlEscape("golden " + f.golden.string() + "\nrun " + f.run.string() + "\n" + line +
                       "\ndiff image " + f.diffImage.string());
        for (const std::string& note : s.notes) x += xmlEscape("\nnote: " + note);
        x += "</failure>\n";
      }
      x += "      <system-out>" + xmlEscape(line);
      if (!f.diffImage.empty())
        x += "\n[[ATTACHMENT|" + xmlEscape(attachmentPath(f.diffImage, o)) + "]]\n";
      x += "</system-out>\n    </testcase>\n";
    }
    x += "  </testsuite>\n";
  }
  x += "</testsuites>\n";
  return x;
}

std::string summaryJson(const CompareResult& r, const CompareOptions& o) {
  json shots = json::array(), diffImages = json::array();
  double replayMs = 0.0;
  for (const ShotResult& s : r.shots) {
    json frames = json::array();
    for (const FrameResult& f : s.frames) {
      frames.push_back(frameJson(f, s, o));
      if (!f.diffImage.empty()) diffImages.push_back(relativeToOut(f.diffImage, o));
    }
    replayMs += s.replayMs;
    shots.push_back({{"name", s.name},
                     {"golden", s.goldenDir.string()},
                     {"run", s.runDir.string()},
                     {"golden_device", s.goldenDevice},
                     {"run_device", s.runDevice},
                     {"driver_differs", s.driverDiffers},
                     {"thresholds", thresholdsJson(s.thresholds)},
                     {"strokes_changed", s.strokesChanged},
                     {"scene_changed", s.sceneChanged},
                     {"classes", s.classes},
                     {"notes", s.notes},
                     {"frames", s.frames.size()},
                     {"failed", s.failed()},
                     {"replay_ms", s.replayMs},
                     {"results", frames}});
  }
  const json summary = {{"locshade_compare", 1},
                        {"locshade_version", replay::kVersion},
                        {"golden", o.golden.string()},
                        {"run", o.run.string()},
                        {"passed", r.failed() == 0},
                        {"frames", r.frames()},
                        {"failed", r.failed()},
                        {"defaults",
                         {{"same_driver", thresholdsJson(kSameDriver)},
                          {"cross_driver", thresholdsJson(kCrossDriver)}}},
                        {"ms", r.ms},
                        {"replay_ms", replayMs},
                        {"junit", r.junit.string()},
                        {"diff_images", diffImages},
                        {"shots", shots}};
  return summary.dump(2) + "\n";
}

void writeReports(const CompareResult& r, const CompareOptions& o) {
  io::writeFileAtomically(r.junit, junitXml(r, o));
  io::writeFileAtomically(r.summary, summaryJson(r, o));
}

}  // namespace locshade::compare
