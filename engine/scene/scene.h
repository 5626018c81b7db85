#pragma once
// Plain CPU data of a loaded glTF scene. Nothing here knows about Vulkan,
// JSON or the editing code; scene::load fills it and checks every reference
// and byte range, so code that reads a Scene may trust its indices.
//
// Conventions: glTF's right-handed, +Y up world; lengths in scene units;
// angles in radians; quaternions are glm::quat (w, x, y, z constructor order).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace locshade::scene {

// One morph target of a primitive. Each array is empty or has one entry per
// vertex of the primitive.
struct MorphTarget {
  std::vector<glm::vec3> positionDeltas;
  std::vector<glm::vec3> normalDeltas;
};

// A triangle-list primitive, in the mesh's own space (the bind pose).
struct Primitive {
  std::vector<glm::vec3> positions;  // one per vertex, never empty
  std::vector<glm::vec3> normals;    // one per vertex, unit length (area-weighted when absent)
  bool normalsComputed = false;      // the file has no NORMAL: `normals` are area-weighted
  std::vector<glm::vec2> uvs;        // TEXCOORD_0, empty when absent
  // Flat base colour per vertex (linear RGBA): the material's base colour
  // factor times its base colour texture sampled at TEXCOORD_0 (when both
  // exist). The toon bands are drawn in this colour.
  std::vector<glm::vec4> baseColors;
  std::vector<std::uint32_t> indices;  // 3 per triangle, each < positions.size()
  // Skinning (JOINTS_0 / WEIGHTS_0); both empty when the primitive has none.
  // joints index the node's skin's joint list; weights are renormalised to
  // sum to 1 (a vertex whose weights sum to 0 gets weight 1 on joint 0).
  std::vector<glm::uvec4> joints;
  std::vector<glm::vec4> weights;
  std::vector<MorphTarget> targets;
  int material = -1;  // index into Scene::materials, -1 for the default material

  std::size_t vertexCount() const { return positions.size(); }
  std::size_t triangleCount() const { return indices.size() / 3; }
  bool isSkinned() const { return !joints.empty(); }
  bool hasMorphs() const { return !targets.empty(); }
};

struct Mesh {
  std::string name;
  std::vector<Primitive> primitives;
  std::vector<float> defaultWeights;  // one per morph target (0 when unspecified)
  // extras.targetNames: one per morph target, or empty when the file has none.
  std::vector<std::string> targetNames;
};

struct Material {
  std::string name;
  glm::vec4 baseColorFactor{1.0f};  // linear RGBA
  // glTF's doubleSided: false (the default, also of the default material)
  // means back faces are culled, as the glTF specification asks and glTF
  // players (three.js, Blender's importer) do.
  bool doubleSided = false;
};

struct Skin {
  std::string name;
  std::vector<int> joints;             // node indices
  std::vector<glm::mat4> inverseBind;  // one per joint (identity when absent)
};

struct Light {
  enum class Type { Directional, Point, Spot };
  std::string name;
  Type type = Type::Directional;
  glm::vec3 color{1.0f};  // linear RGB
  float intensity = 1.0f;
  float range = 0.0f;                    // 0: infinite
  float innerConeAngle = 0.0f;           // spot only, radians
  float outerConeAngle = 0.7853981634f;  // spot only, radians (glTF default pi/4)
};

struct Camera {
  std::string name;
  float yfov = 0.6108652382f;  // radians (35 degrees)
  float aspectRatio = 0.0f;    // 0: use the image's
  float znear = 0.01f;
  float zfar = 0.0f;  // 0: infinite
};

struct Node {
  std::string name;
  int parent = -1;
  std::vector<int> children;
  // Local transform: either TRS or an explicit matrix (glTF allows one).
  glm::vec3 translation{0.0f};
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
  glm::vec3 scale{1.0f};
  std::optional<glm::mat4> matrix;
  int mesh = -1;
  int skin = -1;
  int camera = -1;
  int light = -1;              // KHR_lights_punctual light index
  std::vector<float> weights;  // morph weights overriding the mesh's, empty if none
};

// An animation sampler, already decoded. `values` holds `input.size()`
// elements of `components` floats each (3 per element for CUBICSPLINE:
// in-tangent, value, out-tangent). Weights channels have one component per
// morph target.
struct Sampler {
  enum class Interpolation { Linear, Step, CubicSpline };
  Interpolation interpolation = Interpolation::Linear;
  std::vector<float> input;  // seconds, strictly increasing
  std::vector<float> values;
  int components = 0;  // 3 translation/scale, 4 rotation (x, y, z, w), N weights
};

struct Channel {
  enum class Path { Translation, Rotation, Scale, Weights };
  int sampler = 0;
  int node = 0;
  Path path = Path::Translation;
};

struct Animation {
  std::string name;
  std::vector<Sampler> samplers;
  std::vector<Channel> channels;
  float duration = 0.0f;  // the largest sampler input time
};

// One drawable: a primitive of a mesh node of the default scene. Mesh nodes
// reached twice (instancing) give two instances; edits are per instance.
struct Instance {
  int node = 0;
  int mesh = 0;
  int primitive = 0;
};

struct Scene {
  std::filesystem::path source;  // the file it was loaded from
  std::vector<Node> nodes;
  std::vector<int> roots;  // root nodes of the default scene
  std::vector<Mesh> meshes;
  std::vector<Material> materials;
  std::vector<Skin> skins;
  std::vector<Animation> animations;
  std::vector<Light> lights;
  std::vector<Camera> cameras;
  // Every triangle primitive reachable from `roots`, in depth-first node
  // order, then mesh primitive order. Deterministic.
  std::vector<Instance> instances;

  const Primitive& primitive(const Instance& i) const {
    return meshes[static_cast<std::size_t>(i.mesh)]
        .primitives[static_cast<std::size_t>(i.primitive)];
  }
};

}  // namespace locshade::scene
