// libFuzzer target: the painter's protocol (paint::Painter::handle, every
// message a page or another front end can send) on arbitrary bytes. One
// painter on a small in-memory scene (a 12x12 grid of two named instances
// under two directional lights, with a morph target and an animation) serves
// every input, as a page's session serves every message; it is opened again
// once 64 strokes are applied, so state stays small. An "error" reply is the
// expected answer to a bad message; a crash, a sanitizer report, a leak, an
// exception out of handle() (it never throws for bad input) or a reply that
// is not JSON is a finding. The session's work (poses, strokes, frames at
// 48x27) runs on lavapipe, without the validation layer.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "edit/stroke_log.h"
#include "gpu/context.h"
#include "paint/protocol.h"
#include "scene/load.h"

namespace locshade {
namespace {

using nlohmann::json;

// A grid of n x n quads in the z = 0 plane, as one glTF buffer (positions,
// normals, a morph target's position deltas, u16 indices), drawn by two
// named nodes, with a translation animation of the first.
std::string gridGltf(int n) {
  std::string bin;
  const auto put = [&](const void* p, std::size_t size) {
    bin.append(static_cast<const char*>(p), size);
  };
  const int side = n + 1, vertices = side * side;
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) {
      const float p[3] = {float(x) / float(n) - 0.5f, float(y) / float(n) - 0.5f,
                          0.1f * float((x * 7 + y * 3) % 5) / 5.0f};
      put(p, sizeof p);
    }
  const std::size_t normals = bin.size();
  for (int v = 0; v < vertices; ++v) {
    const float nrm[3] = {0, 0, 1};
    put(nrm, sizeof nrm);
  }
  const std::size_t deltas = bin.size();
  for (int v = 0; v < vertices; ++v) {
    const float d[3] = {0, 0, 0.05f * float(v % 3)};
    put(d, sizeof d);
  }
  const std::size_t indices = bin.size();
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const auto i = static_cast<std::uint16_t>(y * side + x);
      const std::uint16_t quad[6] = {i,
                                     static_cast<std::uint16_t>(i + 1),
                                     static_cast<std::uint16_t>(i + side),
                                     static_cast<std::uint16_t>(i + 1),
                                     static_cast<std::uint16_t>(i + side + 1),
                                     static_cast<std::uint16_t>(i + side)};
      put(quad, sizeof quad);
    }
  const std::size_t times = bin.size() + (4 - bin.size() % 4) % 4;
  bin.resize(times);
  const float keys[2] = {0.0f, 1.0f}, moves[6] = {0, 0, 0, 0.2f, 0, 0};
  put(keys, sizeof keys);
  const std::size_t moved = bin.size();
  put(moves, sizeof moves);
  std::string uri = "data:application/octet-stream;base64,";
  constexpr char kB64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  for (std::size_t i = 0; i < bin.size(); i += 3) {
    std::uint32_t v = static_cast<unsigned char>(bin[i]) << 16;
    if (i + 1 < bin.size()) v |= static_cast<unsigned char>(bin[i + 1]) << 8;
    if (i + 2 < bin.size()) v |= static_cast<unsigned char>(bin[i + 2]);
    uri += kB64[(v >> 18) & 63];
    uri += kB64[(v >> 12) & 63];
    uri += i + 1 < bin.size() ? kB64[(v >> 6) & 63] : '=';
    uri += i + 2 < bin.size() ? kB64[v & 63] : '=';
  }
  const auto view = [](std::size_t offset, std::size_t length) {
    return json{{"buffer", 0}, {"byteOffset", offset}, {"byteLength", length}};
  };
  const std::size_t vec3s = std::size_t(vertices) * 12;
  json doc = {
      {"asset", {{"version", "2.0"}}},
      {"buffers", {{{"byteLength", bin.size()}, {"uri", uri}}}},
      {"bufferViews",
       {view(0, vec3s), view(normals, vec3s), view(deltas, vec3s),
        view(indices, std::size_t(n) * n * 12), view(times, 8), view(moved, 24)}},
      {"accessors",
       {{{"bufferView", 0},
         {"componentType", 5126},
         {"count", vertices},
         {"type", "VEC3"},
         {"min", {-0.5, -0.5, 0}},
         {"max", {0.5, 0.5, 0.1}}},
        {{"bufferView", 1}, {"componentType", 5126}, {"count", vertices}, {"type", "VEC3"}},
        {{"bufferView", 2}, {"componentType", 5126}, {"count", vertices}, {"type", "VEC3"}},
        {{"bufferView", 3}, {"componentType", 5123}, {"count", n * n * 6}, {"type", "SCALAR"}},
        {{"bufferView", 4},
         {"componentType", 5126},
         {"count", 2},
         {"type", "SCALAR"},
         {"min", {0}},
         {"max", {1}}},
        {{"bufferView", 5}, {"componentType", 5126}, {"count", 2}, {"type", "VEC3"}}}},
      {"meshes",
       {{{"name", "grid"},
         {"primitives",
          {{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}}},
            {"indices", 3},
            {"targets", {{{"POSITION", 2}}}}}}},
         {"extras", {{"targetNames", {"Bulge"}}}}}}},
      {"nodes",
       {{{"name", "left"}, {"mesh", 0}, {"translation", {-0.6, 0, 0}}},
        {{"name", "right"}, {"mesh", 0}, {"translation", {0.6, 0, 0}}}}},
      {"scenes", {{{"nodes", {0, 1}}}}},
      {"scene", 0},
      {"animations",
       {{{"samplers", {{{"input", 4}, {"output", 5}}}},
         {"channels", {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "translation"}}}}}}}}}};
  return doc.dump();
}

struct Rig {
  gpu::Context context;
  scene::Scene scene;
  edit::StrokeLog log;
  std::unique_ptr<paint::Painter> painter;

  Rig()
      : context(gpu::ContextOptions{}),
        scene([] {
          const std::string text = gridGltf(12);
          return scene::loadFromMemory(
              {reinterpret_cast<const unsigned char*>(text.data()), text.size()}, "grid.gltf");
        }()),
        log(edit::parseStrokeLog(
            R"({"locshade": 1, "units": "diagonal", "camera": {"eye": [0, 0, 2.5], "target": [0, 0, 0]},
                "lights": [{"type": "directional", "direction": [0.4, -0.3, -1]},
                           {"type": "directional", "direction": [-0.5, 0.2, -1]}],
                "strokes": []})",
            "fuzz.json")) {
    reopen();
  }
  void reopen() {
    paint::PainterSettings settings;
    settings.scenePath = "grid.gltf";  // no --log, no --export: nothing is written
    settings.session.render.width = 48;
    settings.session.render.height = 27;
    painter.reset();
    painter = std::make_unique<paint::Painter>(context, scene, log, settings);
  }
};

}  // namespace
}  // namespace locshade

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static locshade::Rig rig;
  static const bool verbose = std::getenv("LOCSHADE_FUZZ_VERBOSE") != nullptr;
  const std::string_view message(reinterpret_cast<const char*>(data), size);
  const auto replies = rig.painter->handle(message);
  for (const locshade::paint::Outgoing& reply : replies) {
    if (reply.binary) continue;
    const nlohmann::json j =
        nlohmann::json::parse(reply.data);  // a reply that is not JSON throws: a finding
    if (verbose) std::fprintf(stderr, "%s\n", reply.data.substr(0, 300).c_str());
    if (!j.is_object() || !j.contains("type")) std::abort();
  }
  if (rig.painter->session().strokeCount() > 64) rig.reopen();
  return 0;
}
