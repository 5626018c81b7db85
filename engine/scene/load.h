#pragma once
// Loading a glTF 2.0 file into a Scene. The loader trusts nothing in the file:
// every reference index, byte range and float is checked, and external files
// are read only from inside the asset's own folder.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace locshade::scene {

// What a file declares it holds, read from its JSON after its references and
// byte ranges are checked and before any accessor or image is decoded: enough
// to say what loading it and building from it will cost (session/memory.h)
// and refuse it first. Accessors without a bufferView (zeros) count like any
// other: their count is what is decoded.
struct DeclaredPrimitive {
  std::string where;           // "meshes[0].primitives[1]"
  std::string position;        // "meshes[0].primitives[1].attributes.POSITION (accessors[3])"
  std::uint64_t vertices = 0;  // POSITION's count
  std::uint64_t indices = 0;   // the indices' count, or `vertices` when non-indexed
  bool texcoords = false;      // TEXCOORD_0 (or the set a base colour texture reads)
  bool skinned = false;        // JOINTS_0 / WEIGHTS_0
  std::uint64_t morphPositions = 0, morphNormals = 0;  // targets with POSITION, NORMAL deltas
  std::uint64_t instances = 0;  // nodes that draw its mesh (an upper bound of the instances)
};
struct DeclaredScene {
  std::vector<DeclaredPrimitive> primitives;  // the triangle primitives of every mesh
  std::uint64_t imageBytes = 0;               // base colour textures decoded to RGBA8
  std::uint64_t otherValues = 0;              // decoded values of animations and skins
  std::uint64_t nodes = 0;
};

// The bytes the loader holds at its peak for `declared`: the Scene's arrays
// (per vertex: positions, normals, base colours, texture coordinates, skin
// attributes, morph deltas; 4 per index), the decoded images and animations,
// plus the largest transient (one accessor decoded as doubles, or normals
// summed in double).
std::uint64_t decodedBytes(const DeclaredScene& declared);

struct LoadOptions {
  // Called once with what the file declares, before anything is decoded; a
  // budget throws from it to refuse the file (session::checkMemory).
  std::function<void(const DeclaredScene&)> beforeDecoding;
};

// Loads `file`, a .gltf (buffers and images external or in data: URIs) or a
// .glb (told apart by the "glTF" magic, not by the extension).
//
// What ends up in the Scene:
// - meshes: every mesh of the file; each Mesh keeps only its triangle
//   primitives (mode 4 or absent), in file order. Points, lines, strips and
//   fans are skipped, so Instance::primitive indexes the kept list.
// - instances: the triangle primitives of the mesh nodes of the default scene
//   (`scene`, else scene 0, else every root node when there are no scenes),
//   depth-first in children order, then primitive order.
// - normals: NORMAL normalised, or area-weighted from the triangles when
//   absent; a zero-length normal (given, or a vertex on no triangle or only
//   degenerate ones) or one whose float length overflows (components near
//   FLT_MAX) becomes (0, 0, 1).
// - baseColors: baseColorFactor times the base colour texture (sRGB decoded
//   to linear, bilinear unless the sampler's magFilter is NEAREST, wrap modes
//   honoured) at the texture's TEXCOORD set; the factor alone without texture
//   or texture coordinates. A texture without `source` counts as absent.
// - skins: weights renormalised to sum 1; a vertex whose weights sum to 0 gets
//   weight 1 on joint 0. A node whose mesh has JOINTS_0 must have a skin.
// - morph targets: POSITION and NORMAL deltas (TANGENT and others ignored).
// - animations: input times must be finite and strictly increasing (equal
//   times are an error); channels without a target node are skipped.
// - cameras: perspective only; orthographic cameras are skipped (Scene
//   cameras are renumbered and such nodes get camera -1).
// - lights: KHR_lights_punctual directional, point and spot.
//
// Containment: an external URI is percent-decoded and must name a regular
// file inside the folder of `file` (after resolving symlinks); absolute
// paths, URI schemes (file:, http:), ".." escapes, directories, devices and
// files over kMaxFileBytes are refused. Nothing outside the folder is opened.
//
// GLB: version 2, the header's length equal to the file size, chunk lengths
// inside the file (a JSON chunk not padded to 4 bytes is tolerated).
// Floats: every float read (accessors, and JSON numbers such as node
// transforms) must be finite, JSON numbers also within the 32-bit float range.
//
// Throws locshade::Error naming the file, the field and the value for any
// malformed or refused input (Kind::Runtime when `file` itself cannot be
// read). Never prints. Assumes a little-endian host, as glTF data is.
Scene load(const std::filesystem::path& file, const LoadOptions& options = {});

// The same load from bytes in memory (load(file) is this on the file's bytes
// and folder; .gltf and .glb told apart by the magic). `name` stands for the
// file in messages and becomes Scene::source. External URIs resolve inside
// `folder` under the containment rules above; with an empty folder every
// external URI is refused (data: URIs and the GLB BIN chunk still load).
// Throws as load; Kind::Runtime when `folder` cannot be resolved.
Scene loadFromMemory(std::span<const unsigned char> bytes, const std::string& name,
                     const std::filesystem::path& folder = {}, const LoadOptions& options = {});

// Caps that keep a hostile file from exhausting memory.
inline constexpr std::uint64_t kMaxFileBytes = std::uint64_t{1} << 30;  // any file read: 1 GiB
inline constexpr std::uint64_t kMaxJsonStringBytes = std::uint64_t{1}
                                                     << 29;  // a data: URI: 512 MiB
inline constexpr int kMaxJsonDepth = 128;  // nested arrays/objects (tinygltf recurses)
inline constexpr std::uint64_t kMaxAccessorValues = std::uint64_t{1} << 27;  // count * components
// The sum of count * components over every accessor decoded in one load (an
// accessor read twice counts twice): accessors without a bufferView read as
// zeros, so without it a few hundred bytes of JSON could ask for gigabytes.
inline constexpr std::uint64_t kMaxTotalAccessorValues = kMaxAccessorValues;
inline constexpr std::uint64_t kMaxImagePixels = std::uint64_t{1} << 26;  // e.g. 8192 x 8192

}  // namespace locshade::scene
