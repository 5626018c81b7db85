#include "bake/mtoon.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "clock.h"
#include "error.h"
#include "io/png_bytes.h"
#include "scene/srgb.h"
#include "shaders/layout.h"

namespace locshade::bake {
namespace {

// MToon's toony factor for locshade's hard toon step: linearstep over
// [-0.01, 0.01] around the band edge (1.0 would divide by zero in
// linearstep(0, 0, x); the ramp is 0.02 of N.L wide, under a pixel at the
// sizes characters are seen).
constexpr double kToonToony = 0.99;
// The continuous tone is clamp(L.N + o, 0, 1): a ramp 1 wide centred at 0.5,
// which is linearstep(-1 + t, 1 - t, x) of width 2 - 2t = 1.
constexpr double kContinuousToony = 0.5;
constexpr double kContinuousCentre = 0.5;
// UVs this far outside [0, 1] are still taken as inside (float export noise).
constexpr double kUvSlack = 1e-6;

std::string primitiveName(const scene::Scene& scene, const scene::Instance& inst) {
  const std::string& mesh = scene.meshes[static_cast<std::size_t>(inst.mesh)].name;
  return "mesh " + std::to_string(inst.mesh) + (mesh.empty() ? "" : " '" + mesh + "'") +
         " primitive " + std::to_string(inst.primitive);
}

std::string materialName(const scene::Scene& scene, int material) {
  if (material < 0) return "the default material";
  const std::string& name = scene.materials[static_cast<std::size_t>(material)].name;
  return "material " + std::to_string(material) + (name.empty() ? "" : " '" + name + "'");
}

struct Group {
  std::vector<std::size_t> instances;
  bool edited = false;
};

}  // namespace

std::uint8_t quantise(double offset, double base, double step, TextureEncoding encoding) {
  double level = (offset - base) / step;  // 0..255 in linear units
  if (encoding == TextureEncoding::Srgb)
    level = 255.0 * scene::linearToSrgb(std::clamp(level / 255.0, 0.0, 1.0));
  return static_cast<std::uint8_t>(std::clamp(std::lround(level), 0L, 255L));
}

double dequantise(std::uint8_t q, double base, double step, TextureEncoding encoding) {
  const double r = encoding == TextureEncoding::Srgb ? scene::srgbToLinear(q / 255.0) : q / 255.0;
  return base + r * 255.0 * step;
}

namespace {

// What MToon cannot carry: every edited column but light 0's diffuse one.
std::vector<std::string> unbakedNotes(const std::vector<edit::ColumnKey>& columns) {
  std::vector<std::string> notes;
  for (const edit::ColumnKey key : columns) {
    if (key.light == 0 && key.channel == edit::Channel::Diffuse) continue;
    const std::string what = key.channel == edit::Channel::Specular
                                 ? "specular offsets of light " + std::to_string(key.light) +
                                       " are not baked: MToon has no highlight band"
                                 : "diffuse offsets of light " + std::to_string(key.light) +
                                       " are not baked: MToon shifts every light by the same "
                                       "texture, so the bake carries light 0's";
    if (std::find(notes.begin(), notes.end(), "--bake mtoon: " + what) == notes.end())
      notes.push_back("--bake mtoon: " + what);
  }
  return notes;
}

// Which readers decode the texture as it is encoded, and how to choose the other.
std::string encodingNote(TextureEncoding encoding) {
  return encoding == TextureEncoding::Srgb
             ? "--bake mtoon: shading-shift textures are sRGB-encoded (--bake-encoding srgb, the "
               "default), as three-vrm 3.5 decodes them; UniVRM and other readers that follow the "
               "MToon specification decode them as linear and misplace the band: "
               "--bake-encoding linear for those"
             : "--bake mtoon: shading-shift textures are linear (--bake-encoding linear), as the "
               "MToon specification and UniVRM read them; three-vrm 3.5 decodes them as sRGB "
               "(unless the page sets the texture's colorSpace to NoColorSpace): "
               "--bake-encoding srgb for it";
}

// The column of light 0's diffuse offsets in instance i's binding, or -1
// (slot 0 is light 0's diffuse offset: FrameComposer::blendFrame).
std::int32_t editedColumn(const std::vector<render::OffsetBinding>& bindings, std::size_t i) {
  if (bindings.empty() || !bindings[i].buffer) return -1;
  return bindings[i].slotColumn[0];
}

// The drawn primitives of each material, and whether any of them is edited.
std::map<int, Group> materialGroups(const scene::Scene& scene,
                                    const std::vector<render::OffsetBinding>& bindings) {
  std::map<int, Group> groups;
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    const scene::Primitive& prim = scene.primitive(scene.instances[i]);
    if (prim.indices.empty()) continue;
    Group& g = groups[prim.material];
    g.instances.push_back(i);
    g.edited = g.edited || editedColumn(bindings, i) >= 0;
  }
  return groups;
}

// The UV-space draws of an edited material's primitives; refuses a primitive
// without TEXCOORD_0 or with UVs outside [0, 1].
std::vector<UvDraw> uvDraws(const scene::Scene& scene, int material, const Group& group,
                            const std::vector<render::OffsetBinding>& bindings, int frame) {
  std::vector<UvDraw> draws;
  for (const std::size_t i : group.instances) {
    const scene::Instance& inst = scene.instances[i];
    const scene::Primitive& prim = scene.primitive(inst);
    const std::string where =
        "--bake mtoon: " + primitiveName(scene, inst) + " (" + materialName(scene, material) + ")";
    if (prim.uvs.empty())
      throw Error(where + " has no TEXCOORD_0, and its material is edited at frame " +
                  std::to_string(frame) +
                  ": MToon reads the shading shift at TEXCOORD_0; give the primitive UVs or "
                  "its own material");
    glm::vec2 lo = prim.uvs.front(), hi = prim.uvs.front();
    for (const glm::vec2 uv : prim.uvs) {
      lo = glm::min(lo, uv);
      hi = glm::max(hi, uv);
    }
    if (lo.x < -kUvSlack || lo.y < -kUvSlack || hi.x > 1.0 + kUvSlack || hi.y > 1.0 + kUvSlack)
      throw Error(where + ": TEXCOORD_0 spans u " + std::to_string(lo.x) + ".." +
                  std::to_string(hi.x) + ", v " + std::to_string(lo.y) + ".." +
                  std::to_string(hi.y) +
                  ", outside [0, 1]: a repeating texture would give this part the offsets "
                  "of another; the bake needs UVs inside one copy of the texture");
    UvDraw d;
    d.uvs = prim.uvs;
    d.indices = prim.indices;
    const std::int32_t column = editedColumn(bindings, i);
    if (column >= 0) {
      d.keyA = bindings[i].buffer;
      d.keyB = bindings[i].next;
      d.weight = bindings[i].weight;
      d.columns = bindings[i].columns;
      d.column = static_cast<std::uint32_t>(column);
    }
    draws.push_back(d);
  }
  return draws;
}

void refuseConflicts(const scene::Scene& scene, int material, const UvTexture& tex) {
  if (tex.conflicts == 0) return;
  const std::uint32_t x = tex.firstConflict % tex.size, y = tex.firstConflict / tex.size;
  throw Error("--bake mtoon: " + materialName(scene, material) + ": " +
              std::to_string(tex.conflicts) +
              " texel(s) where overlapping UVs carry offsets more than " +
              std::to_string(tex.conflictTolerance) + " apart (the first at u " +
              std::to_string((x + 0.5) / tex.size) + ", v " + std::to_string((y + 0.5) / tex.size) +
              "): one texture cannot hold both edits; give the overlapping parts their "
              "own UVs or materials");
}

// The baked texture as MToon's shading shift: factors and 8-bit texels.
void quantiseInto(MaterialShift& m, const UvTexture& tex, double centre, TextureEncoding encoding) {
  m.covered = tex.covered;
  m.lo = tex.lo;
  m.hi = tex.hi;
  const double lo = std::min<double>(tex.lo, 0.0), hi = std::max<double>(tex.hi, 0.0);
  if (!(hi > lo)) return;
  // 254 steps over the range leave one to spare, so that offset 0 can sit
  // exactly on a level (unedited texels shift by exactly 0) and the 256
  // levels still span [lo, hi].
  m.textured = true;
  m.step = (hi - lo) / 254.0;
  const double base = -std::ceil(-lo / m.step) * m.step;
  m.shift = base - centre;
  m.scale = 255.0 * m.step;
  std::vector<std::uint8_t> texels(tex.texels.size());
  double worst = 0.0;
  for (std::size_t t = 0; t < texels.size(); ++t) {
    const double o = isUncovered(tex.texels[t]) ? 0.0 : tex.texels[t];
    texels[t] = quantise(o, base, m.step, encoding);
    worst = std::max(worst, std::abs(dequantise(texels[t], base, m.step, encoding) - o));
  }
  m.maxQuantisationError = worst;
  m.png = io::greyPng(tex.size, tex.size, texels);
}

}  // namespace

MToonBake bakeMToon(gpu::Context& context, session::Session& session, const MToonOptions& options) {
  const scene::Scene& scene = session.scene();
  const session::Shot& shot = session.shot();
  const auto started = Clock::now();
  MToonBake out;
  out.frame = options.frame;
  out.size = options.texture.size;
  out.encoding = options.encoding;
  // all three layers (time, light and expression keys) at the bake frame
  const std::vector<render::OffsetBinding> bindings =
      session.offsetsAt(session.frame(options.frame));
  const bool continuous = shot.shading.continuous;
  const double centre = continuous ? kContinuousCentre : shot.shading.threshold;
  out.notes = unbakedNotes(session.offsets().columns().keys());
  out.notes.push_back(encodingNote(options.encoding));
  for (const auto& [material, group] : materialGroups(scene, bindings)) {
    MaterialShift m;
    m.material = material;
    m.toony = continuous ? kContinuousToony : kToonToony;
    m.shadeLevel = shot.shading.shadeLevel;
    m.shift = -centre;
    if (group.edited) {
      const UvTexture tex = bakeUv(
          context, uvDraws(scene, material, group, bindings, options.frame), options.texture);
      refuseConflicts(scene, material, tex);
      quantiseInto(m, tex, centre, options.encoding);
    }
    out.materials.push_back(std::move(m));
  }
  out.ms = msSince(started);
  return out;
}

}  // namespace locshade::bake
