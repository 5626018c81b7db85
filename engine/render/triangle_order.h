#pragma once
// The raster pass's triangle order: the same triangles (each with its own
// winding), reordered so that consecutive triangles share vertices. lavapipe
// shades the vertices of an indexed draw in segments of up to 1,024 indices
// through a small direct-mapped cache of 256 entries (Mesa's draw module,
// "vsplit"), so a vertex is shaded again whenever its triangles are far apart
// in the index buffer: 2.2 times per vertex for the ogre as stored, 1.3 after
// this order. Only the index buffer the raster pass draws changes; vertex
// numbering, and so stroke logs and everything the editor reads, stay as they
// are.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace locshade::render {

// Tipsify (Sander, Nehab and Barczak, "Fast Triangle Reordering for Vertex
// Locality and Reduced Overdraw", SIGGRAPH 2007): fans around one vertex at a
// time, choosing the next fanning vertex among the ones just emitted that
// are still in a FIFO cache of `cacheSize` entries. Linear time.
// indices: a triangle list (size a multiple of 3) over `vertexCount` vertices.
// Returns the same triangles in the new order, each as (a, b, c) unchanged.
std::vector<std::uint32_t> tipsify(std::span<const std::uint32_t> indices, std::size_t vertexCount,
                                   std::uint32_t cacheSize);

// The cache size tipsify is given for the raster pass: 24 gave the fewest
// shaded vertices in a model of lavapipe's cache (segments of 1,024 indices,
// 256 direct-mapped entries) on the ogre (1.28 per vertex; 12: 1.32, 48: 1.29,
// 96: 1.38, 160: 1.44).
constexpr std::uint32_t kRasterCacheSize = 24;

// That model: vertices lavapipe's draw module shades for `indices` (one
// indexed triangle-list draw).
std::size_t modelledVertexShading(std::span<const std::uint32_t> indices);

}  // namespace locshade::render
