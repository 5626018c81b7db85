#include "bake/face_map.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <set>
#include <span>
#include <sstream>
#include <utility>

#include "clock.h"
#include "error.h"
#include "gpu/pipeline.h"
#include "io/png_bytes.h"
#include "scene/pose.h"
#include "shaders/face_normals_comp.h"
#include "shaders/layout.h"

namespace locshade::bake {
namespace {

namespace layout = gpu::layout;
constexpr double kPi = std::numbers::pi;
constexpr double kDegree = kPi / 180.0;
// UVs this far outside [0, 1] are still taken as inside (float export noise).
constexpr double kUvSlack = 1e-6;
// Overlapping triangles whose unit normals differ by more than this in a
// component (about 0.06 degrees) are two surfaces on one texel.
constexpr float kNormalSpread = 1e-3f;
// A mean face normal shorter than this (of unit normals) says the face looks
// every way (a closed head): no forward to take from it.
constexpr double kShortestMeanNormal = 0.1;

constexpr VkBufferUsageFlags kStorage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;

std::string quoted(const std::string& name) {
  return "'" + name + "'";
}

// ---- the face ----

// Instances of `face`: a node (its subtree) by name, else a mesh by name; ""
// names the only mesh. Refusals list what there is.
std::vector<std::size_t> faceInstances(const scene::Scene& scene, const std::string& face) {
  const auto names = [&] {
    std::set<std::string> seen;
    std::string list;
    for (const auto& n : scene.nodes)
      if (n.mesh >= 0 && !n.name.empty() && seen.insert(n.name).second)
        list += (list.empty() ? "" : ", ") + quoted(n.name);
    for (const auto& m : scene.meshes)
      if (!m.name.empty() && seen.insert(m.name).second)
        list += (list.empty() ? "" : ", ") + quoted(m.name);
    return list.empty() ? std::string("none has a name") : list;
  };
  std::vector<std::size_t> out;
  const auto triangles = [&](std::size_t i) {
    return !scene.primitive(scene.instances[i]).indices.empty();
  };
  if (face.empty()) {
    std::set<int> meshes;
    for (const auto& inst : scene.instances) meshes.insert(inst.mesh);
    if (meshes.size() != 1)
      throw Error("--face: the scene draws " + std::to_string(meshes.size()) +
                  " meshes; name the face's mesh or node (" + names() + ")");
    for (std::size_t i = 0; i < scene.instances.size(); ++i)
      if (triangles(i)) out.push_back(i);
    return out;
  }
  const auto node = std::find_if(scene.nodes.begin(), scene.nodes.end(),
                                 [&](const scene::Node& n) { return n.name == face; });
  if (node != scene.nodes.end()) {
    const int root = static_cast<int>(node - scene.nodes.begin());
    for (std::size_t i = 0; i < scene.instances.size(); ++i) {
      for (int n = scene.instances[i].node; n >= 0;
           n = scene.nodes[static_cast<std::size_t>(n)].parent) {
        if (n != root) continue;
        if (triangles(i)) out.push_back(i);
        break;
      }
    }
  } else {
    for (std::size_t i = 0; i < scene.instances.size(); ++i) {
      const int mesh = scene.instances[i].mesh;
      if (scene.meshes[static_cast<std::size_t>(mesh)].name == face && triangles(i))
        out.push_back(i);
    }
  }
  if (out.empty())
    throw Error("--face: " + quoted(face) + " names no node or mesh that draws triangles (" +
                names() + ")");
  return out;
}

std::string primitiveName(const scene::Scene& scene, const scene::Instance& inst) {
  const std::string& mesh = scene.meshes[static_cast<std::size_t>(inst.mesh)].name;
  return "mesh " + std::to_string(inst.mesh) + (mesh.empty() ? "" : " " + quoted(mesh)) +
         " primitive " + std::to_string(inst.primitive);
}

// Face shaders read the map at TEXCOORD_0 inside one copy of the texture.
void checkUvs(const scene::Scene& scene, std::span<const std::size_t> instances) {
  for (const std::size_t i : instances) {
    const scene::Instance& inst = scene.instances[i];
    const scene::Primitive& prim = scene.primitive(inst);
    const std::string where = "--bake face-map: " + primitiveName(scene, inst);
    if (prim.uvs.empty())
      throw Error(where + " has no TEXCOORD_0: a face map is read at the face's UVs");
    glm::vec2 lo = prim.uvs.front(), hi = prim.uvs.front();
    for (const glm::vec2 uv : prim.uvs) {
      lo = glm::min(lo, uv);
      hi = glm::max(hi, uv);
    }
    if (lo.x < -kUvSlack || lo.y < -kUvSlack || hi.x > 1.0 + kUvSlack || hi.y > 1.0 + kUvSlack)
      throw Error(where + ": TEXCOORD_0 spans u " + std::to_string(lo.x) + ".." +
                  std::to_string(hi.x) + ", v " + std::to_string(lo.y) + ".." +
                  std::to_string(hi.y) +
                  ", outside [0, 1]: the map needs the face inside one copy of the texture");
  }
}

// ---- the key light and its keys ----

// Light 0's diffuse column in the store, or -1 when nothing edits it.
int keyColumn(const session::OffsetStore& store) {
  const auto& keys = store.columns().keys();
  for (std::size_t c = 0; c < keys.size(); ++c)
    if (keys[c].light == 0 && keys[c].channel == edit::Channel::Diffuse) return static_cast<int>(c);
  return -1;
}

// The store's light keys of light 0 (their indices).
std::vector<std::size_t> keyLightKeys(const session::OffsetStore& store) {
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < store.lightKeys().size(); ++k)
    if (store.lightKeys()[k].light == 0) out.push_back(k);
  return out;
}

// ---- the head's frame ----

glm::dvec3 sceneUp(const session::Shot& shot) {
  return shot.up == render::UpAxis::Z ? glm::dvec3(0, 0, 1) : glm::dvec3(0, 1, 0);
}

// Unit vectors towards light 0 at every frame of the shot, each distinct once.
std::vector<glm::dvec3> lightTrack(const session::Shot& shot) {
  std::vector<glm::dvec3> out;
  for (int f = 0; f < shot.frameCount; ++f) {
    const scene::Pose pose = shot.poseAt(f);
    const render::FrameState state = shot.frameState(f, pose);
    if (state.lights.empty() || state.lights[0].type != render::LightState::Type::Directional)
      continue;
    const glm::dvec3 towards = -glm::normalize(glm::dvec3(state.lights[0].direction));
    if (std::none_of(out.begin(), out.end(), [&](glm::dvec3 d) { return d == towards; }))
      out.push_back(towards);
  }
  return out;
}

HeadFrame headFrame(const session::Session& session, const session::PosedFrame& posed,
                    const FaceMapOptions& options, glm::dvec3 meanNormal,
                    const std::vector<glm::dvec3>& keyTips) {
  const session::Shot& shot = session.shot();
  const scene::Scene& scene = session.scene();
  std::optional<HeadFrame> head;
  std::vector<glm::dvec3> tips = keyTips;  // what the elevation is the mean of
  if (!options.headNode.empty()) {
    const auto node =
        std::find_if(scene.nodes.begin(), scene.nodes.end(),
                     [&](const scene::Node& n) { return n.name == options.headNode; });
    if (node == scene.nodes.end())
      throw Error("--face-frame: no node is named " + quoted(options.headNode));
    const glm::dmat4 world(
        posed.pose().world[static_cast<std::size_t>(node - scene.nodes.begin())]);
    head = orthonormalFrame(glm::dvec3(world[2]), glm::dvec3(world[1]));
    if (!head)
      throw Error("--face-frame: node " + quoted(options.headNode) +
                  "'s +Z and +Y axes give no frame at frame " + std::to_string(posed.frame()));
    head->forwardFrom = "node " + quoted(options.headNode) + " +Z";
    head->upFrom = "node " + quoted(options.headNode) + " +Y";
  } else {
    glm::dvec3 up = sceneUp(shot);
    std::string upFrom =
        std::string("the scene's up axis (") + (shot.up == render::UpAxis::Z ? "+Z" : "+Y") + ")";
    if (const auto normal = planeNormal(keyTips, sceneUp(shot))) {
      up = *normal;
      upFrom = "the plane of light 0's " + std::to_string(keyTips.size()) + " light keys";
    } else {
      const std::vector<glm::dvec3> track = lightTrack(shot);
      if (const auto orbit = planeNormal(track, sceneUp(shot))) {
        up = *orbit;
        upFrom = "the plane of light 0's directions over the shot";
        if (tips.empty()) tips = track;
      }
    }
    if (glm::length(meanNormal) < kShortestMeanNormal)
      throw Error("--face-frame: the face's normals average to " +
                  std::to_string(glm::length(meanNormal)) +
                  " (a closed head looks every way): name the head's node, whose +Z is its forward "
                  "and +Y its up");
    head = orthonormalFrame(meanNormal, up);
    if (!head)
      throw Error("--face-frame: the face's mean normal is parallel to " + upFrom +
                  ": name the head's node, whose +Z is its forward and +Y its up");
    head->forwardFrom = "the face's mean normal";
    head->upFrom = upFrom;
  }
  if (tips.empty()) {
    // no keys: the key light's elevation at the bake frame
    const auto& lights = posed.state().lights;
    if (!lights.empty()) tips.push_back(-glm::normalize(glm::dvec3(lights[0].direction)));
  }
  double sum = 0.0;
  for (const glm::dvec3& t : tips) sum += elevationOf(*head, t);
  head->elevation = tips.empty() ? 0.0 : sum / double(tips.size());
  return *head;
}

// ---- the GPU passes ----

// World unit normals of every face instance at the frame ([vertex][3]).
std::vector<gpu::Buffer> worldNormals(gpu::Context& context, session::Session& session, int frame,
                                      std::span<const std::size_t> instances) {
  const gpu::ComputePipeline& pass = context.computePipeline(
      locshade_spv_face_normals_comp, 2, sizeof(layout::TermsPush), "face_normals");
  std::vector<gpu::Buffer> out;
  for (const std::size_t i : instances) {
    const std::uint32_t vertices = session.offsets().vertexCount(i);
    const session::Session::PosedNormals posed = session.posedNormals(frame, i);
    out.emplace_back(context, std::max<VkDeviceSize>(vertices * 3 * sizeof(float), 16), kStorage,
                     "face normals");
    layout::TermsPush push{};
    push.model = glm::mat4(posed.model);
    push.counts = {vertices, 0, 0, 0};
    context.submit([&](VkCommandBuffer cb) {
      pass.dispatch(cb, {posed.buffer, &out.back()}, &push,
                    gpu::groupsFor(vertices, layout::kGroupSize));
      gpu::passBarrier(cb);  // read by the host (the mean normal) and the UV raster
    });
  }
  return out;
}

// The mean of the face's unit vertex normals (read from the normals pass).
glm::dvec3 meanNormal(const std::vector<gpu::Buffer>& normals, const session::OffsetStore& store,
                      std::span<const std::size_t> instances) {
  glm::dvec3 sum(0.0);
  std::size_t count = 0;
  for (std::size_t j = 0; j < instances.size(); ++j) {
    const auto n = normals[j].as<float>();
    const std::uint32_t vertices = store.vertexCount(instances[j]);
    for (std::uint32_t v = 0; v < vertices; ++v)
      sum += glm::dvec3(n[3 * v], n[3 * v + 1], n[3 * v + 2]);
    count += vertices;
  }
  return count ? sum / double(count) : sum;
}

UvDraw drawOf(const scene::Primitive& prim) {
  UvDraw d;
  d.uvs = prim.uvs;
  d.indices = prim.indices;
  return d;
}

struct Channel {
  UvTexture texture;
  float tolerance = 0.0f;
};

// The sweep's channels, each drawn in UV space: the normal (3), the offset
// without light keys, each light key's offset.
std::vector<Channel> rasterChannels(gpu::Context& context, session::Session& session,
                                    const session::PosedFrame& posed,
                                    std::span<const std::size_t> instances,
                                    const std::vector<gpu::Buffer>& normals,
                                    std::span<const std::size_t> keys,
                                    const UvBakeOptions& texture) {
  const scene::Scene& scene = session.scene();
  const session::OffsetStore& store = session.offsets();
  const int column = keyColumn(store);
  UvBakeOptions options = texture;
  options.dilation = 0;  // the sweep's angles are dilated, not its inputs
  options.keepSpread = true;
  std::vector<std::vector<UvDraw>> draws;
  for (std::uint32_t axis = 0; axis < 3; ++axis) {
    std::vector<UvDraw> channel;
    for (std::size_t j = 0; j < instances.size(); ++j) {
      UvDraw d = drawOf(scene.primitive(scene.instances[instances[j]]));
      d.keyA = &normals[j];
      d.columns = 3;
      d.column = axis;
      channel.push_back(d);
    }
    draws.push_back(std::move(channel));
  }
  // the keyframe blend and the deltas at the frame (valid until the next compose, after the bake)
  const std::vector<render::OffsetBinding> base = session.offsetsWithoutLightKeysAt(posed);
  {
    std::vector<UvDraw> channel;
    for (const std::size_t i : instances) {
      UvDraw d = drawOf(scene.primitive(scene.instances[i]));
      if (!base.empty() && base[i].buffer && base[i].slotColumn[0] >= 0) {
        d.keyA = base[i].buffer;
        d.keyB = base[i].next;
        d.weight = base[i].weight;
        d.columns = base[i].columns;
        d.column = static_cast<std::uint32_t>(base[i].slotColumn[0]);
      }
      channel.push_back(d);
    }
    draws.push_back(std::move(channel));
  }
  for (const std::size_t k : keys) {
    std::vector<UvDraw> channel;
    for (const std::size_t i : instances) {
      UvDraw d = drawOf(scene.primitive(scene.instances[i]));
      if (column >= 0 && store.edited(i)) {
        d.keyA = &store.lightKey(i, k);
        d.columns = static_cast<std::uint32_t>(store.floatsPerKeyframe(i) / store.vertexCount(i));
        d.column = static_cast<std::uint32_t>(column);
      }
      channel.push_back(d);
    }
    draws.push_back(std::move(channel));
  }
  std::vector<UvTexture> textures = bakeUvChannels(context, draws, options);
  std::vector<Channel> channels;
  for (std::size_t c = 0; c < textures.size(); ++c) {
    Channel ch;
    ch.texture = std::move(textures[c]);
    const double range =
        std::max<double>(ch.texture.hi, 0.0) - std::min<double>(ch.texture.lo, 0.0);
    ch.tolerance = c < 3 ? kNormalSpread : static_cast<float>(options.conflictFraction * range);
    channels.push_back(std::move(ch));
  }
  return channels;
}

// The channels drawn, planar, with their spreads and tolerances.
FaceSweepInput sweepInput(const std::vector<Channel>& channels, std::uint32_t size) {
  const std::size_t texels = std::size_t{size} * size;
  FaceSweepInput in;
  in.size = size;
  in.channels = static_cast<std::uint32_t>(channels.size());
  in.planar.resize(channels.size() * texels);
  in.spread.resize(channels.size() * texels);
  for (std::size_t c = 0; c < channels.size(); ++c) {
    const auto at = static_cast<std::ptrdiff_t>(c * texels);
    std::copy(channels[c].texture.texels.begin(), channels[c].texture.texels.end(),
              in.planar.begin() + at);
    std::copy(channels[c].texture.spread.begin(), channels[c].texture.spread.end(),
              in.spread.begin() + at);
    in.tolerance.push_back(channels[c].tolerance);
  }
  return in;
}

// ---- what the CPU does with the angles ----

void countRegions(FaceMap& map) {
  const std::uint32_t n = map.size;
  for (std::size_t t = 0; t < map.flags.size(); ++t) {
    const std::uint32_t f = map.flags[t];
    if (!(f & layout::kFaceCovered)) continue;
    ++map.covered;
    const glm::dvec2 uv{(double(t % n) + 0.5) / n, (double(t / n) + 0.5) / n};
    if (f & (layout::kFaceRightFlipsTwice | layout::kFaceLeftFlipsTwice)) map.flipsTwice.add(uv);
    if (f & (layout::kFaceRightTurnsLit | layout::kFaceLeftTurnsLit)) map.turnsLit.add(uv);
    if (f & layout::kFaceOverlap) map.overlap.add(uv);
    if (f & (layout::kFaceRightElevation | layout::kFaceLeftElevation)) map.elevation.add(uv);
    // the mirrored lookup reads the right map at (1 - u, v) for light from the left
    const std::size_t mirror = (t / n) * n + (n - 1 - t % n);
    const bool mirrorCovered = map.flags[mirror] & layout::kFaceCovered;
    if (!mirrorCovered ||
        std::abs(map.left[t] - map.right[mirror]) > kMirrorToleranceDegrees * kDegree)
      map.asymmetric.add(uv);
  }
}

std::vector<std::uint16_t> quantised(const std::vector<float>& angles, std::uint32_t bits) {
  std::vector<std::uint16_t> out(angles.size());
  for (std::size_t t = 0; t < angles.size(); ++t)
    out[t] = isUncovered(angles[t]) ? 0 : static_cast<std::uint16_t>(encodeAngle(angles[t], bits));
  return out;
}

std::vector<unsigned char> mapPng(const std::vector<float>& angles, std::uint32_t size,
                                  std::uint32_t bits) {
  const std::vector<std::uint16_t> values = quantised(angles, bits);
  if (bits == 16) return io::grey16Png(size, size, values);
  std::vector<std::uint8_t> bytes(values.begin(), values.end());
  return io::greyPng(size, size, bytes);
}

// The flags image: the face in grey by its right-map value, and over it
// yellow where overlapping UVs disagree, red where a texel flips more than
// once, magenta where it turns lit, cyan where its edit depends on the
// elevation (in that order of precedence); uncovered texels near black.
std::vector<unsigned char> flagsPng(const FaceMap& map) {
  std::vector<std::uint8_t> rgb(map.flags.size() * 3, 24);
  for (std::size_t t = 0; t < map.flags.size(); ++t) {
    const std::uint32_t f = map.flags[t];
    if (!(f & layout::kFaceCovered)) continue;
    const auto grey =
        static_cast<std::uint8_t>(64 + std::lround(128.0 * (1.0 - std::cos(map.right[t])) / 2.0));
    std::array<std::uint8_t, 3> c{grey, grey, grey};
    if (f & layout::kFaceOverlap)
      c = {255, 220, 0};
    else if (f & (layout::kFaceRightFlipsTwice | layout::kFaceLeftFlipsTwice))
      c = {230, 30, 30};
    else if (f & (layout::kFaceRightTurnsLit | layout::kFaceLeftTurnsLit))
      c = {220, 40, 220};
    else if (f & (layout::kFaceRightElevation | layout::kFaceLeftElevation))
      c = {0, 200, 220};
    std::copy(c.begin(), c.end(), rgb.begin() + static_cast<std::ptrdiff_t>(3 * t));
  }
  return io::rgbPng(map.size, map.size, rgb);
}

std::string share(std::uint64_t part, std::uint64_t whole) {
  std::ostringstream s;
  s.precision(3);
  s << (whole ? 100.0 * double(part) / double(whole) : 0.0) << " %";
  return s.str();
}

std::string where(const FaceRegion& r) {
  std::ostringstream s;
  s.precision(3);
  s << "u " << r.uvMin.x << ".." << r.uvMax.x << ", v " << r.uvMin.y << ".." << r.uvMax.y;
  return s.str();
}

void addNotes(FaceMap& map, FaceSides sides) {
  const auto note = [&](const FaceRegion& r, const std::string& what) {
    if (r.texels == 0) return;
    map.notes.push_back("--bake face-map: " + std::to_string(r.texels) + " of " +
                        std::to_string(map.covered) + " face texels (" +
                        share(r.texels, map.covered) + ", " + where(r) + ") " + what);
  };
  note(map.flipsTwice,
       "change between lit and shade more than once as the light goes round: no threshold holds "
       "them (the flags image shows them red)");
  note(map.turnsLit,
       "are in shade with the light in front and turn lit further round: a threshold map cannot "
       "hold that (magenta)");
  note(map.overlap,
       "lie where overlapping UVs carry different normals or offsets: one texel, two surfaces "
       "(yellow)");
  note(map.elevation,
       "have an edit whose boundary moves by more than " +
           std::to_string(int(kElevationToleranceDegrees)) + " degrees when the light is " +
           std::to_string(int(kElevationProbeDegrees)) +
           " degrees higher or lower: a map of the horizontal angle cannot follow it (cyan)");
  if (map.mirrored && map.asymmetric.texels > 0 && sides == FaceSides::Mirrored)
    note(map.asymmetric,
         "read a mirrored angle more than 1 degree off for light from the left (--face-sides "
         "mirrored; auto would write a left map)");
}

}  // namespace

void FaceRegion::add(glm::dvec2 uv) {
  uvMin = texels ? glm::min(uvMin, uv) : uv;
  uvMax = texels ? glm::max(uvMax, uv) : uv;
  ++texels;
}

std::uint32_t encodeAngle(double angle, std::uint32_t bits) {
  const double top = bits == 8 ? 255.0 : 65535.0;
  const double v = std::clamp((1.0 - std::cos(angle)) / 2.0, 0.0, 1.0);
  return static_cast<std::uint32_t>(std::lround(v * top));
}

double decodeAngle(std::uint32_t value, std::uint32_t bits) {
  const double top = bits == 8 ? 255.0 : 65535.0;
  return std::acos(std::clamp(1.0 - 2.0 * double(value) / top, -1.0, 1.0));
}

namespace {

// The face of `options`, checked: its instances and UVs, a directional key
// light at the frame; the map's fixed fields filled.
FaceMap faceOf(const session::Session& session, const FaceMapOptions& options) {
  checkBakeSize(options.texture.size);
  if (options.bits != 8 && options.bits != 16)
    throw Error("--face-bits: 8 or 16, got " + std::to_string(options.bits));
  const scene::Scene& scene = session.scene();
  FaceMap map;
  map.frame = options.frame;
  map.size = options.texture.size;
  map.bits = options.bits;
  map.threshold = session.shot().shading.threshold;
  map.instances = faceInstances(scene, options.face);
  for (const std::size_t i : map.instances) map.primitives.push_back(scene.instances[i]);
  map.face =
      options.face.empty()
          ? scene.meshes[static_cast<std::size_t>(scene.instances[map.instances[0]].mesh)].name
          : options.face;
  checkUvs(scene, map.instances);
  const session::PosedFrame posed = session.frame(options.frame);
  if (posed.state().lights.empty() ||
      posed.state().lights[0].type != render::LightState::Type::Directional)
    throw Error(
        "--bake face-map: light 0, the key light a face map is swept for, is not directional at "
        "frame " +
        std::to_string(options.frame));
  return map;
}

// Light 0's light keys: their indices in the store and unit directions of travel.
struct KeyLight {
  std::vector<std::size_t> keys;
  std::vector<glm::dvec3> directions, tips;  // tips: towards the light
};

KeyLight keyLightOf(const session::OffsetStore& store) {
  KeyLight out;
  out.keys = keyLightKeys(store);
  if (out.keys.size() > layout::kFaceMaxKeys)
    throw Error("--bake face-map: light 0 has " + std::to_string(out.keys.size()) +
                " light keys; the sweep blends at most " + std::to_string(layout::kFaceMaxKeys));
  for (const std::size_t k : out.keys) {
    out.directions.push_back(glm::normalize(store.lightKeys()[k].direction));
    out.tips.push_back(-out.directions.back());
  }
  return out;
}

// The GPU part: normals, the head's frame, the channels' UV raster, the sweep.
void sweepAngles(gpu::Context& context, session::Session& session, const FaceMapOptions& options,
                 const KeyLight& key, FaceMap& map) {
  auto stage = Clock::now();
  const session::PosedFrame posed = session.frame(options.frame);
  const std::vector<gpu::Buffer> normals =
      worldNormals(context, session, options.frame, map.instances);
  map.head = headFrame(session, posed, options,
                       meanNormal(normals, session.offsets(), map.instances), key.tips);
  const std::vector<Channel> channels =
      rasterChannels(context, session, posed, map.instances, normals, key.keys, options.texture);
  FaceSweepInput input = sweepInput(channels, map.size);
  map.rasterMs = msSince(stage);
  stage = Clock::now();
  input.rows = faceSweepRows(map.head, key.directions, input.channels);
  input.head = map.head;
  input.threshold = map.threshold;
  input.dilation = options.texture.dilation;
  FaceSweep swept = sweepFace(context, input);
  map.right = std::move(swept.right);
  map.left = std::move(swept.left);
  map.flags = std::move(swept.flags);
  map.sweepMs = msSince(stage);
}

// The CPU part: regions, mirror symmetry, the PNGs, the notes.
void encodeMap(FaceMap& map, FaceSides sides) {
  const auto stage = Clock::now();
  countRegions(map);
  map.mirrored = sides == FaceSides::Mirrored ||
                 (sides == FaceSides::Auto &&
                  double(map.asymmetric.texels) <= kMirrorMismatchShare * double(map.covered));
  map.rightPng = mapPng(map.right, map.size, map.bits);
  if (!map.mirrored) map.leftPng = mapPng(map.left, map.size, map.bits);
  map.flagsPng = flagsPng(map);
  const std::vector<std::uint8_t> bits(map.flags.begin(), map.flags.end());  // kFace* fit 8 bits
  map.maskPng = io::greyPng(map.size, map.size, bits);
  addNotes(map, sides);
  map.encodeMs = msSince(stage);
}

}  // namespace

FaceMap bakeFaceMap(gpu::Context& context, session::Session& session,
                    const FaceMapOptions& options) {
  const auto started = Clock::now();
  FaceMap map = faceOf(session, options);
  const KeyLight key = keyLightOf(session.offsets());
  map.lightKeys = key.keys.size();
  sweepAngles(context, session, options, key, map);
  encodeMap(map, options.sides);
  map.ms = msSince(started);
  return map;
}

}  // namespace locshade::bake
