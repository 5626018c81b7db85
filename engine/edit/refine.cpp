#include "edit/refine.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <string>

#include "edit/wendland.h"
#include "error.h"

namespace locshade::edit {
namespace {

using Kind = ConstraintPoint::Kind;
using detail::PointGrid;

// Pins closer than this × ρ to another pin are one pin. Both are valued 0,
// so no dipole forms and only coincidence is a problem: the pair's
// eigenvalue is ~10δ² (1e-5 at 1e-3), which fp64 Cholesky still resolves,
// and g at the merged point is within ~1e-3·|∇g|·ρ of 0.
constexpr double kPinMerge = 1e-3;

// What the stroke asks of each vertex of D, and where f₀ left it.
struct Region {
  std::vector<glm::dvec3> x;       // position per local index
  std::vector<double> slack;       // term + f₀ − threshold
  std::vector<std::uint8_t> want;  // 1: intended lit
  bool wrong(std::size_t i, double g) const { return (slack[i] + g >= 0.0) != (want[i] != 0); }
};

Region readRegion(const Footprint& fp, const mesh::Topology& topology,
                  const PositionField& positions, const FloatField& term,
                  const FloatField& oldOffset, std::span<const double> firstFit, double threshold,
                  BoundaryBrush brush) {
  Region r;
  r.x.resize(fp.size());
  r.slack.resize(fp.size());
  r.want.resize(fp.size());
  for (std::size_t i = 0; i < fp.size(); ++i) {
    const std::uint32_t v = topology.representative[fp.vertices[i]];
    const double t = term.at(v);
    r.x[i] = positions.at(v);
    r.slack[i] = t + firstFit[i] - threshold;
    // C: the painted state; D − C: the state before the stroke
    r.want[i] = fp.inC[i] != 0 ? brush == BoundaryBrush::Light : t + oldOffset.at(v) >= threshold;
  }
  return r;
}

// Median length of the edges of D at the given vertices (local indices).
double medianEdge(const Footprint& fp, const mesh::Topology& topology, const Region& region,
                  std::span<const std::uint32_t> at) {
  std::vector<double> lengths;
  for (const std::uint32_t i : at)
    for (const std::uint32_t n : topology.neighbours(fp.vertices[i])) {
      const std::uint32_t j = fp.localIndex(n);
      if (j != Footprint::kNotInD) lengths.push_back(glm::length(region.x[j] - region.x[i]));
    }
  if (lengths.empty()) return 0.0;
  auto mid = lengths.begin() + static_cast<std::ptrdiff_t>(lengths.size() / 2);
  std::nth_element(lengths.begin(), mid, lengths.end());
  return *mid;
}

// The correction's sites: vertex sites first in the order added, then pins.
struct Sites {
  std::vector<glm::dvec3> x;
  std::vector<double> value;
  std::vector<std::int64_t> vertex;  // local index, or −1 for a pin
};

// Weights c with Σ_j c_j ψ(‖x_i − x_j‖/ρ) = value_i: a sparse SPD solve.
std::vector<double> solveSites(const Sites& sites, double rho) {
  return detail::wendlandWeights(sites.x, sites.value, rho, "refine");
}

std::vector<glm::dvec3> keepPoints(std::span<const ConstraintPoint> constraints) {
  std::vector<glm::dvec3> keep;
  for (const ConstraintPoint& p : constraints)
    if (p.kind == Kind::KeepOuter || p.kind == Kind::KeepShade) keep.push_back(p.position);
  return keep;
}

// The fitting state across rounds.
class Fitter {
 public:
  Fitter(const Region& region, std::span<const ConstraintPoint> constraints, double rho,
         const LocalRefineOptions& options)
      : region_(region),
        rho_(rho),
        options_(options),
        grid_(region.x, rho),
        keep_(keepPoints(constraints)),
        keepGrid_(keep_, rho),
        keepState_(keep_.size(), kUnseen),
        isSite_(region.x.size(), 0),
        stamp_(region.x.size(), 0) {}

  // A vertex site at local index i: keep points within kPinGap·ρ of it are
  // relaxed, the others within ρ become pins (one per kPinMerge·ρ).
  void addVertex(std::uint32_t i) {
    isSite_[i] = 1;
    vertices_.push_back(i);
    const glm::dvec3 x = region_.x[i];
    keepGrid_.near(x, [&](std::uint32_t p) {
      const double d = glm::length(keep_[p] - x);
      if (d < kPinGap * rho_)
        keepState_[p] = kRelaxed;
      else if (d < rho_ && keepState_[p] == kUnseen)
        keepState_[p] = nearPin(keep_[p]) ? kRelaxed : kPinned;
    });
  }

  // One round: solve, evaluate around the sites, add what is wrong. True
  // when nothing was added (the correction is final).
  bool round() {
    assemble();
    weights_ = solveSites(sites_, rho_);
    evaluate();
    bool added = false;
    const double protect = std::max(kStateGuard, options_.protect);
    for (std::size_t k = 0; k < targets_.size(); ++k) {
      const std::uint32_t i = targets_[k];
      if (isSite_[i]) continue;
      if (region_.wrong(i, values_[k]) || std::abs(region_.slack[i] + values_[k]) < protect) {
        addVertex(i);
        added = true;
      }
    }
    return !added;
  }

  LocalCorrection result() const {
    LocalCorrection out;
    out.support = rho_;
    out.centres = sites_.x;
    out.weights = weights_;
    for (const std::int64_t v : sites_.vertex)
      if (v >= 0) out.siteVertices.push_back(static_cast<std::uint32_t>(v));
    out.targets = targets_;
    out.values = values_;
    out.vertexSites = out.siteVertices.size();
    out.pins = sites_.x.size() - out.vertexSites;
    out.relaxedPins =
        static_cast<std::size_t>(std::count(keepState_.begin(), keepState_.end(), kRelaxed));
    for (std::size_t k = 0; k < targets_.size(); ++k)
      out.wrongAfter += region_.wrong(targets_[k], values_[k]) ? 1u : 0u;
    return out;
  }

 private:
  enum : std::uint8_t { kUnseen, kPinned, kRelaxed };

  // Sites: the vertex sites in the order added, then the pins.
  void assemble() {
    sites_ = {};
    for (const std::uint32_t i : vertices_) {
      const double side = region_.want[i] ? options_.margin : -options_.margin;
      sites_.x.push_back(region_.x[i]);
      sites_.value.push_back(side - region_.slack[i]);  // g = threshold − term ± m − f₀
      sites_.vertex.push_back(i);
    }
    for (std::size_t p = 0; p < keep_.size(); ++p) {
      if (keepState_[p] != kPinned) continue;
      sites_.x.push_back(keep_[p]);
      sites_.value.push_back(0.0);
      sites_.vertex.push_back(-1);
    }
  }

  bool nearPin(glm::dvec3 x) const {
    bool hit = false;
    keepGrid_.near(x, [&](std::uint32_t q) {
      hit = hit || (keepState_[q] == kPinned && glm::length(keep_[q] - x) < kPinMerge * rho_);
    });
    return hit;
  }

  // targets_: D within ρ of a site, ascending; values_: g there, scattered
  // from each site in ascending site order (the order of
  // evaluateCorrection's loop, so both give the same bits).
  void evaluate() {
    ++epoch_;
    targets_.clear();
    if (sums_.size() != region_.x.size()) sums_.assign(region_.x.size(), 0.0);
    for (std::size_t j = 0; j < sites_.x.size(); ++j) {
      const glm::dvec3 site = sites_.x[j];
      const double c = weights_[j];
      grid_.near(site, [&](std::uint32_t i) {
        const double s = glm::length(region_.x[i] - site) / rho_;
        if (s >= 1.0) return;
        if (stamp_[i] != epoch_) {
          stamp_[i] = epoch_;
          targets_.push_back(i);
          sums_[i] = 0.0;
        }
        sums_[i] += c * wendland(s);
      });
    }
    std::sort(targets_.begin(), targets_.end());
    values_.resize(targets_.size());
    for (std::size_t k = 0; k < targets_.size(); ++k) values_[k] = sums_[targets_[k]];
  }

  const Region& region_;
  double rho_;
  LocalRefineOptions options_;
  PointGrid grid_;  // the vertices of D
  std::vector<glm::dvec3> keep_;
  PointGrid keepGrid_;
  std::vector<std::uint8_t> keepState_;
  std::vector<std::uint8_t> isSite_;
  std::vector<std::uint32_t> vertices_;  // vertex sites, in the order added
  Sites sites_;
  std::vector<double> weights_;
  std::vector<std::uint32_t> targets_;
  std::vector<double> values_;
  std::vector<double> sums_;  // per local index, valid where stamp_ is epoch_
  std::vector<std::uint32_t> stamp_;
  std::uint32_t epoch_ = 0;
};

}  // namespace

RefinedOffsets refinedOffsets(const Footprint& footprint, const mesh::Topology& topology,
                              std::span<const double> firstFit, const LocalCorrection& correction) {
  assert(firstFit.size() == footprint.size());
  RefinedOffsets out;
  for (std::size_t k = 0; k < correction.targets.size(); ++k) {
    const std::uint32_t i = correction.targets[k];
    const auto value = static_cast<float>(firstFit[i] + correction.values[k]);
    for (const std::uint32_t c : topology.copiesOf(footprint.vertices[i])) {
      out.copies.push_back(c);
      out.values.push_back(value);
    }
  }
  return out;
}

double evaluateCorrection(const LocalCorrection& correction, glm::dvec3 x) {
  double g = 0.0;
  for (std::size_t j = 0; j < correction.centres.size(); ++j) {
    const double s = glm::length(x - correction.centres[j]) / correction.support;
    if (s < 1.0) g += correction.weights[j] * wendland(s);
  }
  return g;
}

LocalCorrection fitLocalCorrection(const Footprint& footprint, const mesh::Topology& topology,
                                   const PositionField& positions, const FloatField& term,
                                   const FloatField& oldOffset, std::span<const double> firstFit,
                                   std::span<const ConstraintPoint> constraints, double threshold,
                                   BoundaryBrush brush, const LocalRefineOptions& options) {
  assert(firstFit.size() == footprint.size());
  assert(options.margin > 0.0 && options.support > 0.0);
  const Region region =
      readRegion(footprint, topology, positions, term, oldOffset, firstFit, threshold, brush);
  // the vertices f₀ left in the wrong state
  std::vector<std::uint32_t> wrong;
  for (std::uint32_t i = 0; i < footprint.size(); ++i)
    if (region.wrong(i, 0.0)) wrong.push_back(i);
  if (wrong.empty()) return {};
  const double h = medianEdge(footprint, topology, region, wrong);
  // a region of isolated vertices has no edge in D: any support that
  // separates them works; the footprint radius is one
  const double rho = options.support * (h > 0.0 ? h : footprint.radius);

  Fitter fitter(region, constraints, rho, options);
  for (const std::uint32_t i : wrong) fitter.addVertex(i);
  std::size_t rounds = 0;
  bool done = false;
  while (!done && rounds < options.maxRounds) {
    done = fitter.round();
    ++rounds;
  }
  LocalCorrection out = fitter.result();
  out.wrongBefore = wrong.size();
  out.rounds = rounds;
  return out;
}

}  // namespace locshade::edit
