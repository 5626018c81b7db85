// Skins, cameras and lights (declared in load_nodes.h).
#include <cmath>
#include <limits>
#include <numbers>

#include <glm/gtc/type_ptr.hpp>

#include "scene/load_accessor.h"
#include "scene/load_nodes.h"

namespace locshade::scene::detail {

namespace {

// `value` must be finite and in [low, high] (or (low, high] when `open`).
void requireRange(const LoadContext& ctx, double value, double low, double high, bool open,
                  const std::string& where) {
  const bool ok = std::isfinite(value) && (open ? value > low : value >= low) && value <= high;
  if (!ok) {
    ctx.fail(where, number(value) + " is not in " + (open ? "(" : "[") + number(low) + ", " +
                        number(high) + "]");
  }
}

constexpr double kHuge = 3.0e38;  // the float range

Camera loadPerspective(const LoadContext& ctx, const tinygltf::Camera& source,
                       const std::string& where) {
  const auto& p = source.perspective;
  requireRange(ctx, p.yfov, 0.0, std::numbers::pi, true, where + ".perspective.yfov");
  requireRange(ctx, p.znear, 0.0, kHuge, true, where + ".perspective.znear");
  requireRange(ctx, p.aspectRatio, 0.0, kHuge, false, where + ".perspective.aspectRatio");
  requireRange(ctx, p.zfar, 0.0, kHuge, false, where + ".perspective.zfar");
  if (p.zfar != 0.0 && p.zfar <= p.znear) {
    ctx.fail(where + ".perspective.zfar",
             number(p.zfar) + " is not beyond znear " + number(p.znear));
  }
  Camera camera;
  camera.name = source.name;
  camera.yfov = static_cast<float>(p.yfov);
  camera.aspectRatio = static_cast<float>(p.aspectRatio);
  camera.znear = static_cast<float>(p.znear);
  camera.zfar = static_cast<float>(p.zfar);
  return camera;
}

Light::Type lightType(const LoadContext& ctx, const std::string& type, const std::string& where) {
  if (type == "directional") return Light::Type::Directional;
  if (type == "point") return Light::Type::Point;
  if (type == "spot") return Light::Type::Spot;
  ctx.fail(where + ".type", quote(type) + " is not directional, point or spot");
}

Light loadLight(const LoadContext& ctx, const tinygltf::Light& source, const std::string& where) {
  Light light;
  light.name = source.name;
  light.type = lightType(ctx, source.type, where);
  if (!source.color.empty()) {
    if (source.color.size() != 3) ctx.fail(where + ".color", "does not have 3 values");
    for (std::size_t c = 0; c < 3; ++c) {
      requireRange(ctx, source.color[c], 0.0, kHuge, false, where + ".color");
      light.color[static_cast<int>(c)] = static_cast<float>(source.color[c]);
    }
  }
  requireRange(ctx, source.intensity, 0.0, kHuge, false, where + ".intensity");
  requireRange(ctx, source.range, 0.0, kHuge, false, where + ".range");
  light.intensity = static_cast<float>(source.intensity);
  light.range = static_cast<float>(source.range);
  // The shader's light colour is the product, in 32-bit float (and exports
  // write it: an overflow was exported as [null, null, null]).
  for (int c = 0; c < 3; ++c) {
    const double product = double(light.color[c]) * double(light.intensity);
    if (product > double(std::numeric_limits<float>::max()))
      ctx.fail(where, "color[" + std::to_string(c) + "] x intensity = " + number(product) +
                          " is beyond the 32-bit float range");
  }
  if (light.type == Light::Type::Spot) {
    const auto& spot = source.spot;
    requireRange(ctx, spot.outerConeAngle, 0.0, std::numbers::pi / 2.0, true,
                 where + ".spot.outerConeAngle");
    requireRange(ctx, spot.innerConeAngle, 0.0, spot.outerConeAngle, false,
                 where + ".spot.innerConeAngle");
    light.innerConeAngle = static_cast<float>(spot.innerConeAngle);
    light.outerConeAngle = static_cast<float>(spot.outerConeAngle);
  }
  return light;
}

std::vector<glm::mat4> inverseBindMatrices(const LoadContext& ctx, const tinygltf::Skin& source,
                                           const std::string& where) {
  const std::size_t joints = source.joints.size();
  if (source.inverseBindMatrices == -1) return std::vector<glm::mat4>(joints, glm::mat4(1.0f));
  const auto values = readAccessor(ctx, source.inverseBindMatrices, where + ".inverseBindMatrices",
                                   TINYGLTF_TYPE_MAT4, ComponentRule::Float);
  if (values.count < joints) {
    ctx.fail(where + ".inverseBindMatrices",
             std::to_string(values.count) + " matrices for " + std::to_string(joints) + " joints");
  }
  std::vector<glm::mat4> out(joints);
  for (std::size_t j = 0; j < joints; ++j) {
    std::array<float, 16> m{};
    for (std::size_t k = 0; k < 16; ++k) m[k] = static_cast<float>(values.values[j * 16 + k]);
    out[j] = glm::make_mat4(m.data());  // both column-major
  }
  return out;
}

Skin loadSkin(const LoadContext& ctx, std::size_t index) {
  const auto& source = ctx.model.skins[index];
  const std::string where = item("skins", index);
  const std::size_t nodes = ctx.model.nodes.size();
  if (source.joints.empty()) ctx.fail(where + ".joints", "is empty");
  std::vector<bool> seen(nodes, false);
  for (const int joint : source.joints) {
    const std::size_t j = ctx.ref(joint, nodes, where + ".joints", "nodes");
    if (seen[j]) ctx.fail(where + ".joints", "node " + std::to_string(j) + " is listed twice");
    seen[j] = true;
  }
  if (source.skeleton != -1) ctx.ref(source.skeleton, nodes, where + ".skeleton", "nodes");
  Skin skin;
  skin.name = source.name;
  skin.joints = source.joints;
  skin.inverseBind = inverseBindMatrices(ctx, source, where);
  return skin;
}

}  // namespace

std::vector<Camera> loadCameras(const LoadContext& ctx, std::vector<int>& remap) {
  std::vector<Camera> cameras;
  remap.assign(ctx.model.cameras.size(), -1);
  for (std::size_t i = 0; i < ctx.model.cameras.size(); ++i) {
    const auto& source = ctx.model.cameras[i];
    const std::string where = item("cameras", i);
    if (source.type == "orthographic") continue;  // not supported: skipped, nodes get -1
    if (source.type != "perspective") {
      ctx.fail(where + ".type", quote(source.type) + " is not perspective or orthographic");
    }
    remap[i] = static_cast<int>(cameras.size());
    cameras.push_back(loadPerspective(ctx, source, where));
  }
  return cameras;
}

std::vector<Light> loadLights(const LoadContext& ctx) {
  std::vector<Light> lights;
  for (std::size_t i = 0; i < ctx.model.lights.size(); ++i) {
    lights.push_back(loadLight(ctx, ctx.model.lights[i],
                               "extensions.KHR_lights_punctual.lights[" + std::to_string(i) + "]"));
  }
  return lights;
}

std::vector<Skin> loadSkins(const LoadContext& ctx) {
  std::vector<Skin> skins;
  for (std::size_t i = 0; i < ctx.model.skins.size(); ++i) skins.push_back(loadSkin(ctx, i));
  return skins;
}

}  // namespace locshade::scene::detail
