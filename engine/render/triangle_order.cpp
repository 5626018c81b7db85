#include "render/triangle_order.h"

#include <algorithm>
#include <cassert>
#include <limits>

namespace locshade::render {
namespace {

// Triangles around each vertex: CSR offsets and triangle indices.
struct VertexTriangles {
  std::vector<std::uint32_t> begin;  // vertexCount + 1
  std::vector<std::uint32_t> triangles;
};

VertexTriangles vertexTriangles(std::span<const std::uint32_t> indices, std::size_t vertexCount) {
  VertexTriangles vt;
  vt.begin.assign(vertexCount + 1, 0);
  for (std::uint32_t v : indices) ++vt.begin[v + 1];
  for (std::size_t v = 0; v < vertexCount; ++v) vt.begin[v + 1] += vt.begin[v];
  vt.triangles.resize(indices.size());
  std::vector<std::uint32_t> fill(vt.begin.begin(), vt.begin.end() - 1);
  for (std::size_t i = 0; i < indices.size(); ++i)
    vt.triangles[fill[indices[i]]++] = static_cast<std::uint32_t>(i / 3);
  return vt;
}

}  // namespace

std::vector<std::uint32_t> tipsify(std::span<const std::uint32_t> indices, std::size_t vertexCount,
                                   std::uint32_t cacheSize) {
  assert(indices.size() % 3 == 0 && cacheSize > 0);
  const VertexTriangles adjacency = vertexTriangles(indices, vertexCount);
  std::vector<std::uint32_t> live(vertexCount);  // triangles of the vertex not yet emitted
  for (std::size_t v = 0; v < vertexCount; ++v)
    live[v] = adjacency.begin[v + 1] - adjacency.begin[v];
  std::vector<std::uint64_t> stamp(vertexCount, 0);  // when the vertex entered the cache
  std::vector<bool> emitted(indices.size() / 3, false);
  std::vector<std::uint32_t> deadEnds;  // recently emitted vertices, to resume from
  std::vector<std::uint32_t> candidates;
  std::vector<std::uint32_t> out;
  out.reserve(indices.size());
  const std::uint64_t k = cacheSize;
  std::uint64_t time = k + 1;
  std::size_t cursor = 0;  // the next vertex to start from when every dead end is spent
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  std::uint32_t fan = vertexCount > 0 && !indices.empty() ? indices[0] : kNone;
  while (fan != kNone) {
    // Emit every remaining triangle around the fanning vertex.
    candidates.clear();
    for (std::uint32_t j = adjacency.begin[fan]; j < adjacency.begin[fan + 1]; ++j) {
      const std::uint32_t t = adjacency.triangles[j];
      if (emitted[t]) continue;
      emitted[t] = true;
      for (std::uint32_t c = 0; c < 3; ++c) {
        const std::uint32_t v = indices[3 * t + c];
        out.push_back(v);
        deadEnds.push_back(v);
        candidates.push_back(v);
        --live[v];
        if (time - stamp[v] > k) stamp[v] = time++;  // a cache miss: v enters the cache
      }
    }
    // The next fan: the candidate still in the cache after its remaining
    // triangles are emitted (2 new vertices each at most) that entered it
    // earliest, else a dead end, else the next vertex with triangles left.
    std::uint32_t next = kNone;
    std::uint64_t best = 0;
    for (std::uint32_t v : candidates) {
      if (live[v] == 0) continue;
      const std::uint64_t age = time - stamp[v];
      const std::uint64_t priority = age + 2 * std::uint64_t{live[v]} <= k ? age : 0;
      if (next == kNone || priority > best) {
        best = priority;
        next = v;
      }
    }
    while (next == kNone && !deadEnds.empty()) {
      const std::uint32_t v = deadEnds.back();
      deadEnds.pop_back();
      if (live[v] > 0) next = v;
    }
    while (next == kNone && cursor < vertexCount) {
      if (live[cursor] > 0) next = static_cast<std::uint32_t>(cursor);
      ++cursor;
    }
    fan = next;
  }
  assert(out.size() == indices.size());
  return out;
}

std::size_t modelledVertexShading(std::span<const std::uint32_t> indices) {
  constexpr std::size_t kSegment = 1024;  // indices per segment (draw_pt_vsplit.c)
  constexpr std::size_t kMap = 256;       // direct-mapped cache entries, reset per segment
  std::size_t shaded = 0;
  std::vector<std::uint64_t> cache(kMap);
  for (std::size_t s = 0; s < indices.size(); s += kSegment) {
    std::fill(cache.begin(), cache.end(), std::numeric_limits<std::uint64_t>::max());
    for (std::size_t i = s; i < std::min(indices.size(), s + kSegment); ++i) {
      const std::uint32_t v = indices[i];
      if (cache[v % kMap] != v) {
        cache[v % kMap] = v;
        ++shaded;
      }
    }
  }
  return shaded;
}

}  // namespace locshade::render
