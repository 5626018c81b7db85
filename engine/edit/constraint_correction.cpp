#include "edit/constraint_correction.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "edit/wendland.h"

namespace locshade::edit {

using detail::PointGrid;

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
  // scattered from each centre, in ascending centre order, to the points of
  // x within ρ: every point's sum takes its terms in the order of
  // evaluateCorrection's loop
  const PointGrid grid(x, rho);
  std::vector<double> sum(x.size(), 0.0);
  std::vector<std::uint8_t> near(x.size(), 0);
  for (std::size_t j = 0; j < correction.centres.size(); ++j) {
    const glm::dvec3 c = correction.centres[j];
    const double w = correction.weights[j];
    grid.near(c, [&](std::uint32_t i) {
      const double s = glm::length(x[i] - c) / rho;
      if (s < 1.0) {
        sum[i] += w * wendland(s);
        near[i] = 1;
      }
    });
  }
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!near[i]) continue;
    out.indices.push_back(static_cast<std::uint32_t>(i));
    out.values.push_back(sum[i]);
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
