#include "mesh/bvh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <utility>

#include "error.h"

namespace locshade::mesh {
namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr float kInfF = std::numeric_limits<float>::infinity();
constexpr std::uint32_t kMinLeaf = 2;  // smaller ranges are never split
constexpr std::uint32_t kMaxLeaf = 8;  // larger ranges are always split
constexpr int kBins = 16;
constexpr float kTraversalCost = 2.0f;  // relative to one triangle test
// Ray hits at t <= kMinT are ignored, so a ray leaving the surface does not
// hit the triangle it starts on.
constexpr double kMinT = 1e-12;

// Build-time bounds in float: the input positions are floats, so a
// triangle's float box is exact.
struct Box {
  glm::vec3 lo{kInfF};
  glm::vec3 hi{-kInfF};
  void grow(const glm::vec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  void grow(const Box& b) {
    lo = glm::min(lo, b.lo);
    hi = glm::max(hi, b.hi);
  }
  float area() const {
    const glm::vec3 e = hi - lo;
    return e.x < 0.0f ? 0.0f : 2.0f * (e.x * e.y + e.y * e.z + e.z * e.x);
  }
};

// Float bounds that contain the double ones.
float roundDown(double d) {
  float f = static_cast<float>(d);
  if (static_cast<double>(f) > d) f = std::nextafter(f, -kInfF);
  return f;
}
float roundUp(double d) {
  float f = static_cast<float>(d);
  if (static_cast<double>(f) < d) f = std::nextafter(f, kInfF);
  return f;
}

// Ericson, Real-Time Collision Detection, 5.1.5 ClosestPtPointTriangle, as
// barycentric weights of (a, b, c).
glm::dvec3 closestOnTriangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b,
                             const glm::dvec3& c) {
  const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return {1.0, 0.0, 0.0};
  const glm::dvec3 bp = p - b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return {0.0, 1.0, 0.0};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double v = d1 / (d1 - d3);
    return {1.0 - v, v, 0.0};
  }
  const glm::dvec3 cp = p - c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return {0.0, 0.0, 1.0};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double w = d2 / (d2 - d6);
    return {1.0 - w, 0.0, w};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0.0, 1.0 - w, w};
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  return {1.0 - v - w, v, w};
}

// Möller–Trumbore, both faces: t and the weights (u, v) of b and c.
bool intersectTriangle(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& a,
                       const glm::dvec3& b, const glm::dvec3& c, double& t, double& u, double& v) {
  const glm::dvec3 e1 = b - a, e2 = c - a;
  const glm::dvec3 pv = glm::cross(d, e2);
  const double det = glm::dot(e1, pv);
  if (det == 0.0) return false;  // parallel
  const double invDet = 1.0 / det;
  const glm::dvec3 tv = o - a;
  u = glm::dot(tv, pv) * invDet;
  if (!(u >= 0.0 && u <= 1.0)) return false;
  const glm::dvec3 qv = glm::cross(tv, e1);
  v = glm::dot(d, qv) * invDet;
  if (!(v >= 0.0 && u + v <= 1.0)) return false;
  t = glm::dot(e2, qv) * invDet;
  return t > kMinT;
}

// Slab test: the entry parameter of the ray into the box, if it enters it
// within (0, limit]. Axes the ray is parallel to need the origin inside.
bool enterBox(const glm::vec3& lo, const glm::vec3& hi, const glm::dvec3& o, const glm::dvec3& d,
              const glm::dvec3& inv, double limit, double& tnear) {
  double t0 = 0.0, t1 = limit;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) {
      if (o[a] < lo[a] || o[a] > hi[a]) return false;
      continue;
    }
    double ta = (lo[a] - o[a]) * inv[a], tb = (hi[a] - o[a]) * inv[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  tnear = t0;
  return true;
}

double boxDistance2(const glm::vec3& lo, const glm::vec3& hi, const glm::dvec3& p) {
  double d2 = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double d = std::max({static_cast<double>(lo[a]) - p[a], 0.0, p[a] - hi[a]});
    d2 += d * d;
  }
  return d2;
}

// One triangle during the build, kept contiguous so binning streams memory.
struct BuildRef {
  Box box;
  glm::vec3 centroid{0.0f};
  std::uint32_t triangle = 0;
};

// Binned SAH along the longest axis of the centroid bounds. Returns the split
// position in `refs` (begin when the range should stay a leaf).
std::uint32_t splitRange(std::vector<BuildRef>& refs, std::uint32_t begin, std::uint32_t end,
                         const Box& bounds, const Box& centroidBounds) {
  const std::uint32_t count = end - begin;
  if (count <= kMinLeaf) return begin;
  const glm::vec3 extent = centroidBounds.hi - centroidBounds.lo;
  const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : extent.y >= extent.z ? 1 : 2;
  if (!(extent[axis] > 0.0f)) {
    // Every centroid coincides: halve by position in the list.
    return count > kMaxLeaf ? begin + count / 2 : begin;
  }
  // Small ranges get fewer bins: the sweeps, not the binning, dominate there.
  const int bins = std::min(kBins, static_cast<int>(count));
  const double lo = centroidBounds.lo[axis];
  const double scale = static_cast<double>(bins) / static_cast<double>(extent[axis]);
  // In double and clamped before the conversion: a denormal extent made the
  // float scale inf (and 0 * inf a NaN), and centroids of coordinates near
  // the float range overflow; converting either to int is undefined.
  const auto binOf = [&](const BuildRef& r) {
    const double t = (static_cast<double>(r.centroid[axis]) - lo) * scale;
    if (!(t > 0.0)) return 0;
    return t >= static_cast<double>(bins - 1) ? bins - 1 : static_cast<int>(t);
  };
  std::array<Box, kBins> boxes{};
  std::array<std::uint32_t, kBins> counts{};
  for (std::uint32_t i = begin; i < end; ++i) {
    const auto b = static_cast<std::size_t>(binOf(refs[i]));
    boxes[b].grow(refs[i].box);
    ++counts[b];
  }
  // rightCost[b]: area * count of bins b .. bins-1
  std::array<float, kBins> rightCost{};
  Box right;
  std::uint32_t rightCount = 0;
  for (auto b = static_cast<std::size_t>(bins - 1); b > 0; --b) {
    right.grow(boxes[b]);
    rightCount += counts[b];
    rightCost[b] = rightCount ? right.area() * static_cast<float>(rightCount) : kInfF;
  }
  float bestCost = kInfF;
  int bestBin = -1;
  Box left;
  std::uint32_t leftCount = 0;
  for (std::size_t b = 0; b + 1 < static_cast<std::size_t>(bins); ++b) {
    left.grow(boxes[b]);
    leftCount += counts[b];
    if (leftCount == 0) continue;
    const float cost = left.area() * static_cast<float>(leftCount) + rightCost[b + 1];
    if (cost < bestCost) {
      bestCost = cost;
      bestBin = static_cast<int>(b);
    }
  }
  if (bestBin < 0) return count > kMaxLeaf ? begin + count / 2 : begin;
  const float area = bounds.area();
  if (count <= kMaxLeaf && static_cast<float>(count) * area <= kTraversalCost * area + bestCost) {
    return begin;
  }
  const auto mid = std::partition(refs.begin() + begin, refs.begin() + end,
                                  [&](const BuildRef& r) { return binOf(r) <= bestBin; });
  return static_cast<std::uint32_t>(mid - refs.begin());
}

void checkIndices(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices) {
  if (indices.size() % 3 != 0 || indices.size() / 3 >= kNone) {
    throw Error("bvh: " + std::to_string(indices.size()) +
                " indices is not a whole number of triangles");
  }
  for (std::size_t i = 0; i < indices.size(); ++i) {
    if (indices[i] >= positions.size()) {
      throw Error("bvh: indices[" + std::to_string(i) + "] = " + std::to_string(indices[i]) +
                  " is out of range (" + std::to_string(positions.size()) + " vertices)");
    }
  }
}

// Whether triangle t has a finite, non-zero area (the build skips the others).
bool hasArea(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices,
             std::uint32_t t) {
  const glm::dvec3 a(positions[indices[3 * t]]), b(positions[indices[3 * t + 1]]),
      c(positions[indices[3 * t + 2]]);
  const double area2 = glm::length(glm::cross(b - a, c - a));
  return area2 > 0.0 && std::isfinite(area2);
}

// The node box stored for build-time bounds `b`: padded by `pad` and
// rounded outward to float.
void storeBox(const Box& b, const glm::dvec3& pad, glm::vec3& lo, glm::vec3& hi) {
  const glm::dvec3 l = glm::dvec3(b.lo) - pad, h = glm::dvec3(b.hi) + pad;
  lo = {roundDown(l.x), roundDown(l.y), roundDown(l.z)};
  hi = {roundUp(h.x), roundUp(h.y), roundUp(h.z)};
}

// The triangles with a finite, non-zero area; `scale` gets the largest
// distance of their corners from the origin.
std::vector<BuildRef> collectTriangles(std::span<const glm::vec3> positions,
                                       std::span<const std::uint32_t> indices, double& scale) {
  std::vector<BuildRef> refs;
  refs.reserve(indices.size() / 3);
  scale = 0.0;
  for (std::uint32_t t = 0; t < indices.size() / 3; ++t) {
    const glm::vec3& a = positions[indices[3 * t]];
    const glm::vec3& b = positions[indices[3 * t + 1]];
    const glm::vec3& c = positions[indices[3 * t + 2]];
    if (!hasArea(positions, indices, t)) continue;
    BuildRef& r = refs.emplace_back();
    for (const glm::vec3* p : {&a, &b, &c}) r.box.grow(*p);
    r.centroid = (a + b + c) / 3.0f;
    r.triangle = t;
    scale = std::max({scale, glm::length(glm::dvec3(r.box.lo)), glm::length(glm::dvec3(r.box.hi))});
  }
  return refs;
}

}  // namespace

Bvh::Bvh(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices) {
  checkIndices(positions, indices);
  input_.assign(positions.begin(), positions.end());
  positions_.assign(positions.begin(), positions.end());
  indices_.assign(indices.begin(), indices.end());
  double scale = 0.0;
  std::vector<BuildRef> refs = collectTriangles(positions, indices, scale);
  if (refs.empty()) return;
  // Node boxes are padded a little beyond rounding error, so pruning by box
  // never drops a triangle that ties the best hit.
  const glm::dvec3 pad(1e-9 * scale);

  struct Task {
    std::uint32_t begin, end, parent;  // parent: the inner node whose right child this is
  };
  std::vector<Task> stack{{0, static_cast<std::uint32_t>(refs.size()), kNone}};
  while (!stack.empty()) {
    const Task task = stack.back();
    stack.pop_back();
    const auto index = static_cast<std::uint32_t>(nodes_.size());
    if (task.parent != kNone) nodes_[task.parent].first = index;
    Box bounds, centroidBounds;
    for (std::uint32_t i = task.begin; i < task.end; ++i) {
      bounds.grow(refs[i].box);
      centroidBounds.grow(refs[i].centroid);
    }
    Node& node = nodes_.emplace_back();
    storeBox(bounds, pad, node.lo, node.hi);
    node.first = task.begin;
    node.count = task.end - task.begin;
    const std::uint32_t mid = splitRange(refs, task.begin, task.end, bounds, centroidBounds);
    if (mid == task.begin) continue;  // leaf
    nodes_[index].count = 0;
    // Depth-first: the left child is built next, so it lands at index + 1.
    stack.push_back({mid, task.end, index});
    stack.push_back({task.begin, mid, kNone});
  }
  order_.resize(refs.size());
  for (std::size_t i = 0; i < refs.size(); ++i) order_[i] = refs[i].triangle;
}

bool Bvh::fittedTo(std::span<const glm::vec3> positions) const {
  return positions.size() == input_.size() &&
         std::memcmp(positions.data(), input_.data(), positions.size_bytes()) == 0;
}

bool Bvh::refit(std::span<const glm::vec3> positions) {
  if (positions.size() != input_.size()) return false;
  // the same triangles have area: the tree's (in order_), and no other
  std::vector<std::uint8_t> inTree(indices_.size() / 3, 0);
  for (const std::uint32_t t : order_) inTree[t] = 1;
  for (std::uint32_t t = 0; t < inTree.size(); ++t)
    if ((inTree[t] != 0) != hasArea(positions, indices_, t)) return false;
  // leaves from their triangles, inner nodes from their children: every
  // child comes after its parent (depth-first order), so one backward sweep
  std::vector<Box> boxes(nodes_.size());
  double scale = 0.0;
  for (std::size_t k = nodes_.size(); k-- > 0;) {
    const Node& node = nodes_[k];
    Box& box = boxes[k];
    if (node.count > 0) {
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i)
        for (std::uint32_t c = 0; c < 3; ++c) box.grow(positions[indices_[3 * order_[i] + c]]);
      scale = std::max({scale, glm::length(glm::dvec3(box.lo)), glm::length(glm::dvec3(box.hi))});
    } else {
      box.grow(boxes[k + 1]);
      box.grow(boxes[node.first]);
    }
  }
  // the build's padding, from the same scale (the largest corner distance)
  const glm::dvec3 pad(1e-9 * scale);
  for (std::size_t k = 0; k < nodes_.size(); ++k)
    storeBox(boxes[k], pad, nodes_[k].lo, nodes_[k].hi);
  input_.assign(positions.begin(), positions.end());
  positions_.assign(positions.begin(), positions.end());
  return true;
}

std::optional<SurfacePoint> Bvh::raycast(glm::dvec3 origin, glm::dvec3 direction) const {
  if (nodes_.empty() || direction == glm::dvec3(0.0)) return std::nullopt;
  const glm::dvec3 inv = 1.0 / direction;
  double bestT = kInf, bestU = 0.0, bestV = 0.0;
  std::uint32_t bestTriangle = kNone;
  struct Entry {
    std::uint32_t node;
    double tnear;
  };
  std::vector<Entry> stack;
  stack.reserve(64);
  double tnear = 0.0;
  if (enterBox(nodes_[0].lo, nodes_[0].hi, origin, direction, inv, kInf, tnear)) {
    stack.push_back({0, tnear});
  }
  while (!stack.empty()) {
    const Entry entry = stack.back();
    stack.pop_back();
    if (entry.tnear > bestT) continue;  // ties are still visited
    const Node& node = nodes_[entry.node];
    if (node.count > 0) {
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
        const std::uint32_t t = order_[i];
        double hitT = 0.0, u = 0.0, v = 0.0;
        if (!intersectTriangle(origin, direction, positions_[indices_[3 * t]],
                               positions_[indices_[3 * t + 1]], positions_[indices_[3 * t + 2]],
                               hitT, u, v)) {
          continue;
        }
        if (hitT < bestT || (hitT == bestT && t < bestTriangle)) {
          bestT = hitT, bestU = u, bestV = v, bestTriangle = t;
        }
      }
      continue;
    }
    // Push the farther child first so the nearer one is searched first.
    std::array<Entry, 2> children{{{entry.node + 1, kInf}, {node.first, kInf}}};
    std::array<bool, 2> hit{};
    for (std::size_t k = 0; k < 2; ++k) {
      const Node& child = nodes_[children[k].node];
      hit[k] = enterBox(child.lo, child.hi, origin, direction, inv, bestT, children[k].tnear);
    }
    if (hit[0] && hit[1] && children[0].tnear < children[1].tnear) {
      std::swap(children[0], children[1]);
      std::swap(hit[0], hit[1]);
    }
    for (std::size_t k = 0; k < 2; ++k) {
      if (hit[k]) stack.push_back(children[k]);
    }
  }
  if (bestTriangle == kNone) return std::nullopt;
  SurfacePoint result;
  result.triangle = bestTriangle;
  result.barycentric = {1.0 - bestU - bestV, bestU, bestV};
  result.position = result.barycentric.x * positions_[indices_[3 * bestTriangle]] +
                    result.barycentric.y * positions_[indices_[3 * bestTriangle + 1]] +
                    result.barycentric.z * positions_[indices_[3 * bestTriangle + 2]];
  result.distance = bestT;
  return result;
}

std::optional<SurfacePoint> Bvh::closestPoint(glm::dvec3 point) const {
  if (nodes_.empty()) return std::nullopt;
  double bestD2 = kInf;
  SurfacePoint best;
  std::uint32_t bestTriangle = kNone;
  struct Entry {
    std::uint32_t node;
    double d2;
  };
  std::vector<Entry> stack;
  stack.reserve(64);
  stack.push_back({0, boxDistance2(nodes_[0].lo, nodes_[0].hi, point)});
  while (!stack.empty()) {
    const Entry entry = stack.back();
    stack.pop_back();
    if (entry.d2 > bestD2) continue;  // ties are still visited
    const Node& node = nodes_[entry.node];
    if (node.count > 0) {
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
        const std::uint32_t t = order_[i];
        const glm::dvec3& a = positions_[indices_[3 * t]];
        const glm::dvec3& b = positions_[indices_[3 * t + 1]];
        const glm::dvec3& c = positions_[indices_[3 * t + 2]];
        const glm::dvec3 w = closestOnTriangle(point, a, b, c);
        const glm::dvec3 q = w.x * a + w.y * b + w.z * c;
        const double d2 = glm::dot(q - point, q - point);
        if (d2 < bestD2 || (d2 == bestD2 && t < bestTriangle)) {
          bestD2 = d2, bestTriangle = t;
          best.barycentric = w, best.position = q;
        }
      }
      continue;
    }
    std::array<Entry, 2> children{{{entry.node + 1, 0.0}, {node.first, 0.0}}};
    for (Entry& child : children) {
      child.d2 = boxDistance2(nodes_[child.node].lo, nodes_[child.node].hi, point);
    }
    if (children[0].d2 < children[1].d2) std::swap(children[0], children[1]);
    for (const Entry& child : children) {
      if (child.d2 <= bestD2) stack.push_back(child);
    }
  }
  if (bestTriangle == kNone) return std::nullopt;  // a non-finite query point
  best.triangle = bestTriangle;
  best.distance = std::sqrt(bestD2);
  return best;
}

}  // namespace locshade::mesh
