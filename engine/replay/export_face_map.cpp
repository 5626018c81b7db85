#include "replay/export_face_map.h"

#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>

#include "io/atomic_file.h"
#include "shaders/layout.h"

namespace locshade::replay {
namespace {

using nlohmann::json;
namespace layout = gpu::layout;

constexpr double kDegrees = 180.0 / std::numbers::pi;

json vec3(glm::dvec3 v) {
  return {v.x, v.y, v.z};
}

json regionJson(const bake::FaceRegion& r) {
  json out = {{"texels", r.texels}};
  if (r.texels) out["uv_box"] = {{r.uvMin.x, r.uvMin.y}, {r.uvMax.x, r.uvMax.y}};
  return out;
}

const char* kConvention =
    "threshold map: a texel is lit where value >= (1 - dot(forward, L)) / 2, L the unit direction "
    "towards the key light projected on the head's horizontal plane (forward, right) and "
    "normalised; value = (1 - cos(angle)) / 2 stored in [0, 1], angle the light's angle from "
    "forward at which the texel stops being lit (0: light from the front, 180: from behind)";

std::string_view asText(const std::vector<unsigned char>& bytes) {
  return {reinterpret_cast<const char*>(bytes.data()), bytes.size()};
}

}  // namespace

json faceMapJson(const bake::FaceMap& map) {
  json primitives = json::array();
  for (const scene::Instance& inst : map.primitives) {
    primitives.push_back({{"node", inst.node}, {"mesh", inst.mesh}, {"primitive", inst.primitive}});
  }
  json notes = map.notes;
  return {
      {"convention", kConvention},
      {"value", "(1 - cos(angle)) / 2"},
      {"bits", map.bits},
      {"texcoord", 0},
      {"angle_range_degrees", {0.0, 180.0}},
      {"lit_at_zero", "every texel whose value is above 0: the light in front lights the face"},
      {"lit_side",
       "the side the light is on: the map (or the right map) holds light from the head's right, "
       "right = forward x up"},
      {"mirrored", map.mirrored},
      {"left", map.mirrored ? "light from the head's left reads the map at (1 - u, v)"
                            : "light from the head's left reads the left map at (u, v)"},
      {"forward", vec3(map.head.forward)},
      {"up", vec3(map.head.up)},
      {"right", vec3(map.head.right)},
      {"forward_from", map.head.forwardFrom},
      {"up_from", map.head.upFrom},
      {"elevation_degrees", map.head.elevation * kDegrees},
      {"elevation",
       "the light's height above the head's horizontal plane that the map was swept at; the "
       "lookup ignores elevation"},
      {"frame", map.frame},
      {"size", map.size},
      {"light", map.light},
      {"channel", "diffuse"},
      {"threshold", map.threshold},
      {"light_keys", map.lightKeys},
      {"face", map.face},
      {"primitives", std::move(primitives)},
      {"covered_texels", map.covered},
      {"unrepresentable",
       {{"flips_more_than_once", regionJson(map.flipsTwice)},
        {"turns_lit", regionJson(map.turnsLit)},
        {"overlapping_uvs", regionJson(map.overlap)},
        {"depends_on_elevation", regionJson(map.elevation)}}},
      {"mirror_mismatch", regionJson(map.asymmetric)},
      {"mask_bits",
       {{"covered", layout::kFaceCovered},
        {"right_flips_more_than_once", layout::kFaceRightFlipsTwice},
        {"right_turns_lit", layout::kFaceRightTurnsLit},
        {"left_flips_more_than_once", layout::kFaceLeftFlipsTwice},
        {"left_turns_lit", layout::kFaceLeftTurnsLit},
        {"overlapping_uvs", layout::kFaceOverlap},
        {"right_depends_on_elevation", layout::kFaceRightElevation},
        {"left_depends_on_elevation", layout::kFaceLeftElevation}}},
      {"notes", std::move(notes)}};
}

json faceMapReportJson(const bake::FaceMap& map) {
  json out = faceMapJson(map);
  out["ms"] = map.ms;
  out["ms_split"] = {{"raster", map.rasterMs}, {"sweep", map.sweepMs}, {"encode", map.encodeMs}};
  return out;
}

std::vector<std::filesystem::path> writeFaceMapFiles(const std::filesystem::path& dir,
                                                     const bake::FaceMap& map) {
  std::filesystem::create_directories(dir);
  std::vector<std::filesystem::path> written;
  const auto write = [&](const char* name, const std::vector<unsigned char>& bytes) {
    written.push_back(dir / name);
    io::writeFileAtomically(written.back(), asText(bytes));
  };
  json meta = faceMapJson(map);
  meta["files"] = {
      {"map", "face-map.png"}, {"flags", "face-map-flags.png"}, {"mask", "face-map-mask.png"}};
  write("face-map.png", map.rightPng);
  if (!map.mirrored) {
    meta["files"]["left"] = "face-map-left.png";
    write("face-map-left.png", map.leftPng);
  }
  write("face-map-flags.png", map.flagsPng);
  write("face-map-mask.png", map.maskPng);
  written.push_back(dir / "face-map.json");
  io::writeFileAtomically(written.back(), meta.dump(1) + "\n");
  return written;
}

json addFaceMapImages(json& gltf, io::BinBuilder& bin, const bake::FaceMap& map) {
  json& images = gltf["images"];
  if (!images.is_array()) images = json::array();
  const auto add = [&](const std::vector<unsigned char>& png, const std::string& name) {
    images.push_back({{"bufferView", io::addBufferView(gltf, bin, png, std::nullopt)},
                      {"mimeType", "image/png"},
                      {"name", name}});
    return images.size() - 1;
  };
  json meta = faceMapJson(map);
  const std::string frame = ", frame " + std::to_string(map.frame);
  meta["images"] = {{"map", add(map.rightPng, "locshade face map" + frame)}};
  if (!map.mirrored) meta["images"]["left"] = add(map.leftPng, "locshade face map, left" + frame);
  meta["images"]["mask"] = add(map.maskPng, "locshade face map mask" + frame);
  return meta;
}

}  // namespace locshade::replay
