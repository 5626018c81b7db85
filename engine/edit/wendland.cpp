#include "edit/wendland.h"

#include <algorithm>
#include <string>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "error.h"

namespace locshade::edit {

double wendland(double s) {
  if (s >= 1.0) return 0.0;
  const double t = 1.0 - s;
  const double t2 = t * t;
  return t2 * t2 * (4.0 * s + 1.0);
}

namespace detail {

std::vector<double> wendlandWeights(std::span<const glm::dvec3> centres,
                                    std::span<const double> values, double rho, const char* what,
                                    double* residual) {
  assert(centres.size() == values.size());
  const auto n = static_cast<Eigen::Index>(centres.size());
  const PointGrid grid(centres, rho);
  std::vector<Eigen::Triplet<double>> entries;
  for (std::size_t i = 0; i < centres.size(); ++i)
    grid.near(centres[i], [&](std::uint32_t j) {
      if (j > i) return;  // the lower triangle
      const double s = glm::length(centres[i] - centres[j]) / rho;
      if (s < 1.0)
        entries.emplace_back(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j),
                             wendland(s));
    });
  Eigen::SparseMatrix<double> a(n, n);
  a.setFromTriplets(entries.begin(), entries.end());
  const Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower> llt(a);
  if (llt.info() != Eigen::Success)
    throw Error(std::string(what) + ": the local correction's system is not positive definite (" +
                    std::to_string(n) + " sites, support " + std::to_string(rho) +
                    "): coincident sites",
                Error::Kind::Runtime);
  const Eigen::Map<const Eigen::VectorXd> v(values.data(), n);
  const Eigen::VectorXd c = llt.solve(v);
  if (residual) {
    const Eigen::VectorXd ac = a.selfadjointView<Eigen::Lower>() * c;
    *residual = n > 0 ? (ac - v).cwiseAbs().maxCoeff() : 0.0;
  }
  return {c.data(), c.data() + n};
}

double wendlandSum(const PointGrid& grid, std::span<const glm::dvec3> centres,
                   std::span<const double> weights, double rho, glm::dvec3 x,
                   std::vector<std::uint32_t>& scratch) {
  scratch.clear();
  grid.near(x, [&](std::uint32_t j) { scratch.push_back(j); });
  std::sort(scratch.begin(), scratch.end());
  double g = 0.0;
  for (const std::uint32_t j : scratch) {
    const double s = glm::length(x - centres[j]) / rho;
    if (s < 1.0) g += weights[j] * wendland(s);
  }
  return g;
}

}  // namespace detail
}  // namespace locshade::edit
