#include "edit/constraint_correction.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "edit/wendland.h"

namespace locshade::edit {

using detail::PointGrid;

namespace {

// The cells (of size `cell`, over the centres' bounding box) that hold a
// centre or touch one that does: a point within `cell` of a centre lies in
// one of them. A bitmap, or when the box would need more than kMaxCells
// cells (centres spread over a region a thousand supports wide), no filter.
class Occupancy {
 public:
  static constexpr std::size_t kMaxCells = std::size_t{1} << 24;  // 2 MB of bits

  Occupancy(std::span<const glm::dvec3> centres, double cell) : cell_(cell) {
    lo_ = glm::dvec3(std::numeric_limits<double>::infinity());
    glm::dvec3 hi(-std::numeric_limits<double>::infinity());
    for (const glm::dvec3& c : centres) {
      lo_ = glm::min(lo_, c);
      hi = glm::max(hi, c);
    }
    lo_ -= glm::dvec3(cell);  // one cell of margin on every side
    const glm::dvec3 cells = glm::floor((hi - lo_) / cell) + 2.0;
    if (!(cells.x * cells.y * cells.z <= double(kMaxCells))) return;  // no filter
    dims_ = glm::ivec3(cells);
    bits_.assign(std::size_t(dims_.x) * std::size_t(dims_.y) * std::size_t(dims_.z), 0);
    for (const glm::dvec3& c : centres) {
      const glm::ivec3 q(glm::floor((c - lo_) / cell));
      // clamped: rounding may put a centre on the margin's cell
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx)
            bits_[index(glm::clamp(q + glm::ivec3(dx, dy, dz), glm::ivec3(0), dims_ - 1))] = 1;
    }
  }
  bool near(glm::dvec3 p) const {
    if (bits_.empty()) return true;
    const glm::dvec3 q = glm::floor((p - lo_) / cell_);
    if (!(q.x >= 0.0 && q.y >= 0.0 && q.z >= 0.0 && q.x < dims_.x && q.y < dims_.y &&
          q.z < dims_.z))
      return false;
    return bits_[index(glm::ivec3(q))] != 0;
  }

 private:
  std::size_t index(glm::ivec3 q) const {
    return (std::size_t(q.z) * std::size_t(dims_.y) + std::size_t(q.y)) * std::size_t(dims_.x) +
           std::size_t(q.x);
  }
  double cell_;
  glm::dvec3 lo_;
  glm::ivec3 dims_{0};
  std::vector<std::uint8_t> bits_;
};

}  // namespace

ConstraintCorrection fitConstraintCorrection(std::span<const glm::dvec3> points,
                                             std::span<const double> residuals, double support) {
  assert(points.size() == residuals.size());
  assert(support > 0.0);
  ConstraintCorrection out;
  out.support = support;
  if (points.empty()) return out;
  // groups: each point joins the first earlier centre within the merge distance
  const double merge = kCorrectionMerge * support;
  const PointGrid grid(points, merge);
  std::vector<std::uint8_t> isCentre(points.size(), 0);
  std::vector<double> values;
  std::vector<glm::dvec3> mergedPoints;
  std::vector<double> mergedResiduals;
  for (std::size_t i = 0; i < points.size(); ++i) {
    bool joins = false;
    grid.near(points[i], [&](std::uint32_t j) {
      joins = joins || (j < i && isCentre[j] && glm::length(points[i] - points[j]) < merge);
    });
    if (joins) {
      mergedPoints.push_back(points[i]);
      mergedResiduals.push_back(residuals[i]);
      continue;
    }
    isCentre[i] = 1;
    out.centres.push_back(points[i]);
    values.push_back(residuals[i]);
  }
  out.merged = mergedPoints.size();
  out.weights =
      detail::wendlandWeights(out.centres, values, support, "constraint correction", &out.residual);
  const CorrectionValues g = correctionAt(out, mergedPoints);
  std::vector<double> left = mergedResiduals;
  for (std::size_t k = 0; k < g.indices.size(); ++k) left[g.indices[k]] -= g.values[k];
  for (const double r : left) out.residual = std::max(out.residual, std::abs(r));
  return out;
}

CorrectionValues correctionAt(const ConstraintCorrection& correction,
                              std::span<const glm::dvec3> x) {
  CorrectionValues out;
  if (correction.empty() || x.empty()) return out;
  const double rho = correction.support;
  // candidates: the points in or next to a cell of a centre (cells of ρ),
  // so that only they are binned below (the centres lie on curves; most of
  // a stroke's region is far from them)
  const Occupancy occupied(correction.centres, rho);
  std::vector<std::uint32_t> candidates;
  std::vector<glm::dvec3> cx;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (occupied.near(x[i])) {
      candidates.push_back(static_cast<std::uint32_t>(i));
      cx.push_back(x[i]);
    }
  // scattered from each centre, in ascending centre order, to the
  // candidates within ρ: every point's sum takes its terms in the order of
  // evaluateCorrection's loop
  const PointGrid grid(cx, rho);
  std::vector<double> sum(cx.size(), 0.0);
  std::vector<std::uint8_t> near(cx.size(), 0);
  for (std::size_t j = 0; j < correction.centres.size(); ++j) {
    const glm::dvec3 c = correction.centres[j];
    const double w = correction.weights[j];
    grid.near(c, [&](std::uint32_t k) {
      const double s = glm::length(cx[k] - c) / rho;
      if (s < 1.0) {
        sum[k] += w * wendland(s);
        near[k] = 1;
      }
    });
  }
  for (std::size_t k = 0; k < cx.size(); ++k) {
    if (!near[k]) continue;
    out.indices.push_back(candidates[k]);
    out.values.push_back(sum[k]);
  }
  return out;
}

double evaluateCorrection(const ConstraintCorrection& correction, glm::dvec3 x) {
  double g = 0.0;
  for (std::size_t j = 0; j < correction.centres.size(); ++j) {
    const double s = glm::length(x - correction.centres[j]) / correction.support;
    if (s < 1.0) g += correction.weights[j] * wendland(s);
  }
  return g;
}

double medianEdgeLength(const Footprint& footprint, const mesh::Topology& topology,
                        const PositionField& positions, std::size_t stride) {
  std::vector<double> lengths;
  for (std::size_t i = 0; i < footprint.size(); i += std::max<std::size_t>(stride, 1)) {
    const std::uint32_t w = footprint.vertices[i];
    const glm::dvec3 p = positions.at(topology.representative[w]);
    for (const std::uint32_t n : topology.neighbours(w))
      if (footprint.localIndex(n) != Footprint::kNotInD)
        lengths.push_back(glm::length(positions.at(topology.representative[n]) - p));
  }
  if (lengths.empty()) return 0.0;
  const auto mid = lengths.begin() + static_cast<std::ptrdiff_t>(lengths.size() / 2);
  std::nth_element(lengths.begin(), mid, lengths.end());
  return *mid;
}

}  // namespace locshade::edit
