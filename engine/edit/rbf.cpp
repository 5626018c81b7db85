#include "edit/rbf.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <numeric>
#include <optional>
#include <sstream>
#include <utility>

#include <Eigen/Dense>

#include "edit/rbf_sum.h"
#include "error.h"

#ifdef LOCSHADE_OPENBLAS
extern "C" void openblas_set_num_threads(int threads);
#endif

namespace locshade::edit {
namespace {

using Eigen::Index;

// OpenBLAS on one thread: a stroke's matrices (a few hundred rows per
// greedy round) are too small for its thread pool, whose idle workers spin
// in sched_yield; on this 2-core machine two threads measured slower than
// one (full-fidelity stroke solve, medians: 88-141 ms against 78-83 ms, under
// load) and they would compete with the replay's image writers.
void singleThreadedBlas() {
#ifdef LOCSHADE_OPENBLAS
  static const bool once = [] {
    openblas_set_num_threads(1);
    return true;
  }();
  (void)once;
#endif
}
using Eigen::MatrixXd;
using Eigen::VectorXd;

// Below this estimated reciprocal condition number the LDLT fallback gives up.
constexpr double kMinRcond = 1e-14;

Index toIndex(std::size_t i) {
  return static_cast<Index>(i);
}

std::string num(double v) {
  std::ostringstream s;
  s << std::setprecision(6) << v;
  return s.str();
}

void validateInput(std::span<const glm::dvec3> points, std::span<const double> values,
                   const RbfOptions& options) {
  if (points.size() != values.size())
    throw Error("rbf: " + std::to_string(points.size()) + " points but " +
                std::to_string(values.size()) + " values");
  if (points.empty()) throw Error("rbf: no constraint points");
  for (std::size_t i = 0; i < points.size(); ++i) {
    const glm::dvec3 p = points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw Error("rbf: point " + std::to_string(i) + " is not finite");
    if (!std::isfinite(values[i]))
      throw Error("rbf: value " + std::to_string(i) + " is not finite (" + num(values[i]) + ")");
  }
  if (!(options.regularisation >= 0.0) || !std::isfinite(options.regularisation))
    throw Error("rbf: regularisation must be finite and >= 0 (got " + num(options.regularisation) +
                ")");
  if (!(options.mergeDistance >= 0.0) || !(options.valueTolerance >= 0.0) ||
      !(options.flatness >= 0.0))
    throw Error("rbf: mergeDistance, valueTolerance and flatness must be >= 0");
}

struct Frame {
  glm::dvec3 centre{0.0};
  double scale = 1.0;
};

// The centroid and the largest distance from it (1 for a single point).
Frame computeFrame(std::span<const glm::dvec3> points) {
  Frame frame;
  glm::dvec3 sum(0.0);
  for (const glm::dvec3& p : points) sum += p;
  frame.centre = sum / static_cast<double>(points.size());
  double r2 = 0.0;
  for (const glm::dvec3& p : points) {
    const glm::dvec3 d = p - frame.centre;
    r2 = std::max(r2, glm::dot(d, d));
  }
  if (!std::isfinite(r2)) throw Error("rbf: point coordinates too large (extent overflows)");
  frame.scale = r2 > 0.0 ? std::sqrt(r2) : 1.0;
  return frame;
}

// Normalised constraints: u = (x − centre) / scale, with their values and the
// index of the input point each came from.
struct Constraints {
  std::vector<glm::dvec3> u;
  std::vector<double> y;
  std::vector<std::size_t> source;
};

// Eigen-decomposition of the covariance of the points: eigenvalues ascending.
Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> principalAxes(const std::vector<glm::dvec3>& u) {
  glm::dvec3 mean(0.0);
  for (const glm::dvec3& p : u) mean += p;
  mean /= static_cast<double>(u.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const glm::dvec3& p : u) {
    const Eigen::Vector3d d(p.x - mean.x, p.y - mean.y, p.z - mean.z);
    cov += d * d.transpose();
  }
  cov /= static_cast<double>(u.size());
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov);
}

// Merges points closer than mergeDistance (normalised units) whose values
// agree; conflicting ones throw unless regularising. A sweep along the main
// principal axis keeps it near O(l log l) for spread-out points.
Constraints mergeCoincident(const std::vector<glm::dvec3>& u, std::span<const double> values,
                            const Frame& frame, const RbfOptions& options,
                            std::size_t& mergedCount) {
  const std::size_t n = u.size();
  const Eigen::Vector3d a = principalAxes(u).eigenvectors().col(2);
  const glm::dvec3 axis(a.x(), a.y(), a.z());
  std::vector<double> proj(n);
  for (std::size_t i = 0; i < n; ++i) proj[i] = glm::dot(u[i], axis);
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) {
    return proj[i] < proj[j] || (proj[i] == proj[j] && i < j);
  });

  double maxAbs = 1.0;
  for (double v : values) maxAbs = std::max(maxAbs, std::abs(v));
  const double valueTol = options.valueTolerance * maxAbs;
  const double tol = options.mergeDistance;
  constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> rep(n, kNone);
  mergedCount = 0;
  for (std::size_t pa = 0; pa < n; ++pa) {
    const std::size_t ia = order[pa];
    if (rep[ia] != kNone) continue;
    rep[ia] = ia;
    for (std::size_t pb = pa + 1; pb < n && proj[order[pb]] - proj[ia] <= tol; ++pb) {
      const std::size_t ib = order[pb];
      if (rep[ib] != kNone) continue;
      const double d = glm::length(u[ib] - u[ia]);
      if (d > tol) continue;
      if (std::abs(values[ib] - values[ia]) <= valueTol) {
        rep[ib] = ia;
        ++mergedCount;
      } else if (options.regularisation == 0.0) {
        throw Error("rbf: constraint points " + std::to_string(std::min(ia, ib)) + " and " +
                    std::to_string(std::max(ia, ib)) + " coincide (" + num(d * frame.scale) +
                    " apart, merge distance " + num(tol * frame.scale) +
                    ") but have conflicting values " + num(values[ia]) + " and " + num(values[ib]) +
                    "; remove one or fit with regularisation > 0");
      }
    }
  }
  Constraints c;
  for (std::size_t i = 0; i < n; ++i) {
    if (rep[i] != i) continue;
    c.u.push_back(u[i]);
    c.y.push_back(values[i]);
    c.source.push_back(i);
  }
  return c;
}

// The fit in normalised coordinates: g(u) = Σ v_i ‖u − u_i‖ + c_0 + Σ_j c_j (a_j·u).
struct NormalisedFit {
  VectorXd v;
  VectorXd c;
  std::vector<glm::dvec3> axes;  // a_j, the principal axes kept
  double condition = 1.0;
  std::string method;
};

// Principal axes whose RMS extent exceeds `flatness` (at most l − 1 of them).
std::vector<glm::dvec3> polynomialAxes(const std::vector<glm::dvec3>& u, double flatness) {
  std::vector<glm::dvec3> axes;
  if (u.size() < 2) return axes;
  const auto eig = principalAxes(u);
  for (Index j = 2; j >= 0; --j) {
    const double extent = std::sqrt(std::max(eig.eigenvalues()(j), 0.0));
    if (extent <= flatness || axes.size() + 1 >= u.size()) break;
    const Eigen::Vector3d a = eig.eigenvectors().col(j);
    axes.emplace_back(a.x(), a.y(), a.z());
  }
  return axes;
}

// A − λI with A_ij = ‖u_i − u_j‖.
MatrixXd kernelMatrix(const std::vector<glm::dvec3>& u, double lambda) {
  const Index n = toIndex(u.size());
  MatrixXd a(n, n);
  for (Index j = 0; j < n; ++j) {
    a(j, j) = -lambda;
    for (Index i = j + 1; i < n; ++i) {
      const double r = glm::length(u[static_cast<std::size_t>(i)] - u[static_cast<std::size_t>(j)]);
      a(i, j) = r;
      a(j, i) = r;
    }
  }
  return a;
}

MatrixXd polynomialMatrix(const std::vector<glm::dvec3>& u, const std::vector<glm::dvec3>& axes) {
  const Index n = toIndex(u.size());
  MatrixXd p(n, toIndex(axes.size() + 1));
  for (Index i = 0; i < n; ++i) {
    p(i, 0) = 1.0;
    for (std::size_t j = 0; j < axes.size(); ++j)
      p(i, toIndex(j + 1)) = glm::dot(axes[j], u[static_cast<std::size_t>(i)]);
  }
  return p;
}

// Null-space method: w = Q₂z with (−Q₂ᵀAQ₂)z = −Q₂ᵀy, then Rc = Q₁ᵀ(y − Aw).
void solveNullSpace(const MatrixXd& a, const MatrixXd& p, const VectorXd& y, NormalisedFit& fit) {
  const Index n = a.rows();
  const Index k = p.cols();
  const Index m = n - k;
  const Eigen::HouseholderQR<MatrixXd> qr(p);
  const auto q = qr.householderQ();
  fit.v = VectorXd::Zero(n);
  fit.method = "null-space";
  if (m > 0) {
    MatrixXd qaq = q.adjoint() * a;
    qaq = qaq * q;
    const MatrixXd reduced =
        -0.5 * (qaq.bottomRightCorner(m, m) + qaq.bottomRightCorner(m, m).transpose());
    const VectorXd qy = q.adjoint() * y;
    const VectorXd rhs = -qy.tail(m);
    VectorXd z;
    const Eigen::LLT<MatrixXd> llt(reduced);
    if (llt.info() == Eigen::Success) {
      z = llt.solve(rhs);
      fit.condition = 1.0 / llt.rcond();
      fit.method += " LLT";
    } else {
      const Eigen::LDLT<MatrixXd> ldlt(reduced);
      const double rcond = ldlt.info() == Eigen::Success ? ldlt.rcond() : 0.0;
      if (!(rcond > kMinRcond))
        throw Error("rbf: the reduced RBF system is singular (reciprocal condition " + num(rcond) +
                        "): constraint points too close together; merge them or "
                        "fit with regularisation > 0",
                    Error::Kind::Runtime);
      z = ldlt.solve(rhs);
      fit.condition = 1.0 / rcond;
      fit.method += " LDLT (LLT failed)";
    }
    fit.v.tail(m) = z;
    fit.v = q * fit.v;
  }
  const VectorXd t = q.adjoint() * (y - a * fit.v);
  fit.c = qr.matrixQR().topLeftCorner(k, k).triangularView<Eigen::Upper>().solve(t.head(k));
}

// Rank-revealing solve of the saddle system [[A, P], [Pᵀ, 0]] [v; c] = [y; 0].
void solveSaddle(const MatrixXd& a, const MatrixXd& p, const VectorXd& y, RbfSolver solver,
                 NormalisedFit& fit) {
  const Index n = a.rows();
  const Index k = p.cols();
  const Index size = n + k;
  MatrixXd m = MatrixXd::Zero(size, size);
  m.topLeftCorner(n, n) = a;
  m.topRightCorner(n, k) = p;
  m.bottomLeftCorner(k, n) = p.transpose();
  VectorXd rhs = VectorXd::Zero(size);
  rhs.head(n) = y;
  VectorXd x;
  Index rank = 0;
  if (solver == RbfSolver::FullPivLU) {
    const Eigen::FullPivLU<MatrixXd> lu(m);
    rank = lu.rank();
    x = lu.solve(rhs);
    fit.condition = 1.0 / lu.rcond();
    fit.method = "saddle FullPivLU";
  } else {
    const Eigen::ColPivHouseholderQR<MatrixXd> qr(m);
    rank = qr.rank();
    x = qr.solve(rhs);
    const auto d = qr.matrixQR().diagonal().cwiseAbs();
    fit.condition = d.maxCoeff() / d.minCoeff();
    fit.method = "saddle ColPivHouseholderQR";
  }
  if (rank < size)
    throw Error("rbf: the RBF saddle system is rank-deficient (rank " + std::to_string(rank) +
                    " of " + std::to_string(size) + ") with " + fit.method,
                Error::Kind::Runtime);
  fit.v = x.head(n);
  fit.c = x.tail(k);
}

NormalisedFit fitNormalised(const Constraints& c, const RbfOptions& options) {
  NormalisedFit fit;
  fit.axes = polynomialAxes(c.u, options.flatness);
  const MatrixXd a = kernelMatrix(c.u, options.regularisation);
  const MatrixXd p = polynomialMatrix(c.u, fit.axes);
  const VectorXd y = Eigen::Map<const VectorXd>(c.y.data(), toIndex(c.y.size()));
  if (options.solver == RbfSolver::NullSpace)
    solveNullSpace(a, p, y, fit);
  else
    solveSaddle(a, p, y, options.solver, fit);
  if (!fit.v.allFinite() || !fit.c.allFinite())
    throw Error("rbf: the solve produced non-finite weights (" + fit.method + ")",
                Error::Kind::Runtime);
  return fit;
}

// Converts a normalised fit to world units (w_i = v_i / scale, P's slope / scale).
RbfFit assemble(std::span<const glm::dvec3> points, const Frame& frame, const Constraints& c,
                const NormalisedFit& nf, const RbfOptions& options) {
  RbfFit fit;
  fit.centre = frame.centre;
  fit.scale = frame.scale;
  fit.centres.reserve(c.source.size());
  fit.weights.reserve(c.source.size());
  for (std::size_t i = 0; i < c.source.size(); ++i) {
    fit.centres.push_back(points[c.source[i]]);
    fit.weights.push_back(nf.v(toIndex(i)) / frame.scale);
  }
  fit.sourceIndex = c.source;
  glm::dvec3 slope(0.0);
  for (std::size_t j = 0; j < nf.axes.size(); ++j) slope += nf.c(toIndex(j + 1)) * nf.axes[j];
  slope /= frame.scale;
  const double c0 = nf.c(0);
  fit.polyCentred = glm::dvec4(c0, slope);
  fit.poly = glm::dvec4(c0 - glm::dot(slope, frame.centre), slope);
  fit.conditionEstimate = nf.condition;
  fit.polynomialRank = static_cast<int>(nf.axes.size() + 1);
  fit.regularisation = options.regularisation;
  fit.method = nf.method;
  return fit;
}

// |f(x_i) − y_i| at every input point.
std::vector<double> residuals(const RbfFit& fit, std::span<const glm::dvec3> points,
                              std::span<const double> values) {
  std::vector<double> r = evaluateRbf(fit, points);
  for (std::size_t i = 0; i < points.size(); ++i) r[i] = std::abs(r[i] - values[i]);
  return r;
}

double maxOf(const std::vector<double>& r) {
  double m = 0.0;
  for (double v : r) m = std::max(m, v);
  return m;
}

struct Prepared {
  Frame frame;
  Constraints constraints;
  std::size_t merged = 0;
};

Prepared prepare(std::span<const glm::dvec3> points, std::span<const double> values,
                 const RbfOptions& options) {
  validateInput(points, values, options);
  Prepared p;
  p.frame = computeFrame(points);
  std::vector<glm::dvec3> u(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    u[i] = (points[i] - p.frame.centre) / p.frame.scale;
  p.constraints = mergeCoincident(u, values, p.frame, options, p.merged);
  return p;
}

Constraints subset(const Constraints& all, const std::vector<std::size_t>& chosen) {
  Constraints c;
  for (std::size_t i : chosen) {
    c.u.push_back(all.u[i]);
    c.y.push_back(all.y[i]);
    c.source.push_back(all.source[i]);
  }
  return c;
}

// Farthest-point sample of `count` constraints, starting from the one
// farthest from the centroid (ties to the lowest index). O(l · count), on
// squared distances. With `nearest`, it gets every point's squared distance
// to its nearest pick (0 at the picks).
std::vector<std::size_t> farthestPointSample(const std::vector<glm::dvec3>& u, std::size_t count,
                                             std::vector<double>* nearest = nullptr) {
  std::vector<std::size_t> chosen;
  std::vector<double> dist(u.size(), std::numeric_limits<double>::infinity());
  std::size_t next = 0;
  for (std::size_t i = 1; i < u.size(); ++i)
    if (glm::dot(u[i], u[i]) > glm::dot(u[next], u[next])) next = i;
  while (chosen.size() < count) {
    chosen.push_back(next);
    dist[next] = 0.0;
    std::size_t best = next;
    double bestDist = -1.0;
    const glm::dvec3 x = u[next];
    for (std::size_t i = 0; i < u.size(); ++i) {
      const glm::dvec3 d = u[i] - x;
      dist[i] = std::min(dist[i], glm::dot(d, d));
      if (dist[i] > bestDist) {
        bestDist = dist[i];
        best = i;
      }
    }
    if (!(bestDist > 0.0)) break;  // every point is a pick (or coincides with one)
    next = best;
  }
  if (nearest) *nearest = std::move(dist);
  return chosen;
}

// ---- incremental greedy ----------------------------------------------------
//
// The greedy fit grows its centre set every round; refactorising the reduced
// matrix each time costs Σ m_k³. Instead the null space of Pᵀ is spanned by a
// basis tied to k anchor points S (chosen by column-pivoted QR of Pᵀ, so P_S
// is as well conditioned as the points allow): every other centre i carries
// its own weight and the anchors' weights follow, w_S = Σ_i w_i λ_iᵀ with
// λ_i = −p_i P_S⁻¹, which satisfies Pᵀw = 0 exactly. In that basis the reduced
// matrix entry of two non-anchor centres,
//   B_ij = A_ij + λ_i·a_j + a_i·λ_j + λ_iᵀ A_SS λ_j   (a_i = distances to S),
// depends on i and j alone, so adding centres appends rows to −B and its
// Cholesky factor grows by a triangular solve: the whole greedy run costs
// about one m³/3 factorisation of its final size. −B is positive definite for
// distinct points (φ = r is conditionally negative definite of order 1);
// a failed factorisation (points too close for the basis) falls back to
// refitting each round with the orthogonal null-space method.
class IncrementalFit {
 public:
  IncrementalFit(const Constraints& all, const std::vector<glm::dvec3>& axes, double lambda)
      : all_(all), axes_(axes), k_(toIndex(axes.size() + 1)), lambda_(lambda) {}

  // Picks the anchors; false when P has no well-conditioned k points.
  bool chooseAnchors() {
    const Index l = toIndex(all_.u.size());
    if (l < k_) return false;
    MatrixXd pt(k_, l);
    for (Index i = 0; i < l; ++i) pt.col(i) = row(static_cast<std::size_t>(i)).transpose();
    const Eigen::ColPivHouseholderQR<MatrixXd> qr(pt);
    if (qr.rank() < k_) return false;
    MatrixXd ps(k_, k_);
    for (Index s = 0; s < k_; ++s) {
      anchors_.push_back(static_cast<std::size_t>(qr.colsPermutation().indices()(s)));
      ps.row(s) = row(anchors_.back());
    }
    psLu_ = Eigen::FullPivLU<MatrixXd>(ps);
    if (!psLu_.isInvertible() || psLu_.rcond() < 1e-12) return false;
    psInvT_ = psLu_.inverse().transpose();
    ass_.setZero();
    for (Index s = 0; s < k_; ++s)
      for (Index t = 0; t < k_; ++t)
        ass_(s, t) = glm::length(all_.u[anchors_[static_cast<std::size_t>(s)]] -
                                 all_.u[anchors_[static_cast<std::size_t>(t)]]);
    ys_.setZero();
    for (Index s = 0; s < k_; ++s) ys_(s) = all_.y[anchors_[static_cast<std::size_t>(s)]];
    return true;
  }
  const std::vector<std::size_t>& anchors() const { return anchors_; }
  std::size_t size() const { return members_.size(); }

  // Appends centres (indices into the constraints, none an anchor or already
  // in). False when −B is not numerically positive definite.
  bool add(const std::vector<std::size_t>& added) {
    const Index r = toIndex(members_.size());
    const Index n = toIndex(added.size());
    if (n == 0) return true;
    std::vector<Point> fresh;
    fresh.reserve(added.size());
    for (std::size_t i : added) fresh.push_back(point(i));
    reserve(r + n);
    // C = −B(new, old), S = −B(new, new)
    MatrixXd c(n, r);
    for (Index j = 0; j < r; ++j)
      for (Index a = 0; a < n; ++a)
        c(a, j) = -entry(fresh[static_cast<std::size_t>(a)], points_[static_cast<std::size_t>(j)]);
    MatrixXd snn(n, n);
    for (Index a = 0; a < n; ++a)
      for (Index b = 0; b <= a; ++b) {
        const double v =
            -entry(fresh[static_cast<std::size_t>(a)], fresh[static_cast<std::size_t>(b)]);
        snn(a, b) = v;
        snn(b, a) = v;
      }
    if (r > 0) {
      // L_NR = C L_RR⁻ᵀ, i.e. L_RR L_NRᵀ = Cᵀ
      MatrixXd x = c.transpose();
      l_.topLeftCorner(r, r).triangularView<Eigen::Lower>().solveInPlace(x);
      l_.block(r, 0, n, r) = x.transpose();
      snn.noalias() -= x.transpose() * x;
    }
    const Eigen::LLT<MatrixXd> llt(snn);
    if (llt.info() != Eigen::Success) return false;
    l_.block(r, r, n, n) = llt.matrixL();
    const double d = l_.block(r, r, n, n).diagonal().cwiseAbs().minCoeff();
    const double dmax = l_.block(r, r, n, n).diagonal().cwiseAbs().maxCoeff();
    if (!(d > 0.0) || !std::isfinite(dmax)) return false;
    minDiag_ = std::min(minDiag_, d);
    maxDiag_ = std::max(maxDiag_, dmax);
    for (std::size_t a = 0; a < added.size(); ++a) {
      members_.push_back(added[a]);
      points_.push_back(fresh[a]);
    }
    return true;
  }

  // Solves for the current centres: the anchors first, then the members in
  // the order they were added.
  NormalisedFit solve() const {
    const Index r = toIndex(members_.size());
    VectorXd rhs(r);  // −Zᵀy
    for (Index i = 0; i < r; ++i) {
      const Point& p = points_[static_cast<std::size_t>(i)];
      rhs(i) = -(p.y + p.lambda.dot(ys_));
    }
    const auto lower = l_.topLeftCorner(r, r).triangularView<Eigen::Lower>();
    lower.solveInPlace(rhs);
    lower.transpose().solveInPlace(rhs);  // now w_R
    NormalisedFit fit;
    fit.axes = axes_;
    fit.v.resize(k_ + r);
    Eigen::Vector4d ws = Eigen::Vector4d::Zero();
    for (Index i = 0; i < r; ++i) ws += rhs(i) * points_[static_cast<std::size_t>(i)].lambda;
    fit.v.head(k_) = ws.head(k_);
    fit.v.tail(r) = rhs;
    // the anchors' rows of (A − λI)w + Pc = y: P_S c = y_S − ((A − λI)w)_S
    Eigen::Vector4d aw = ass_ * ws - lambda_ * ws;
    for (Index i = 0; i < r; ++i) aw += rhs(i) * points_[static_cast<std::size_t>(i)].a;
    const VectorXd t = (ys_ - aw).head(k_);
    fit.c = psLu_.solve(t);
    const double ratio = maxDiag_ / minDiag_;
    fit.condition = r > 0 ? ratio * ratio : 1.0;
    fit.method = "null-space incremental LLT";
    return fit;
  }

  // The centres in solve() order, as constraint indices.
  std::vector<std::size_t> order() const {
    std::vector<std::size_t> o = anchors_;
    o.insert(o.end(), members_.begin(), members_.end());
    return o;
  }

 private:
  // A centre with what its reduced-matrix entries need. k ≤ 4: the vectors
  // are padded with zeros, which changes no dot product.
  struct Point {
    glm::dvec3 u;
    double y;
    Eigen::Vector4d lambda, a, g;  // λ_i, distances to the anchors, A_SS λ_i
  };

  Eigen::RowVectorXd row(std::size_t i) const {
    Eigen::RowVectorXd p(k_);
    p(0) = 1.0;
    for (std::size_t j = 0; j < axes_.size(); ++j)
      p(toIndex(j + 1)) = glm::dot(axes_[j], all_.u[i]);
    return p;
  }

  Point point(std::size_t i) const {
    Point p;
    p.u = all_.u[i];
    p.y = all_.y[i];
    p.lambda.setZero();
    p.a.setZero();
    // λ = −p P_S⁻¹ (a row), i.e. P_Sᵀ λᵀ = −pᵀ
    const VectorXd lam = -(psInvT_ * row(i).transpose());
    for (Index s = 0; s < k_; ++s) {
      p.lambda(s) = lam(s);
      p.a(s) = glm::length(all_.u[i] - all_.u[anchors_[static_cast<std::size_t>(s)]]);
    }
    p.g = ass_ * p.lambda;
    return p;
  }

  // B_ij − λ(δ_ij + λ_i·λ_j): the reduced (A − λI) in the anchor basis.
  double entry(const Point& i, const Point& j) const {
    const double aij = glm::length(i.u - j.u);
    double b = aij + i.lambda.dot(j.a) + i.a.dot(j.lambda) + i.lambda.dot(j.g);
    if (lambda_ != 0.0) b -= lambda_ * ((&i == &j ? 1.0 : 0.0) + i.lambda.dot(j.lambda));
    return b;
  }

  void reserve(Index size) {
    if (size <= l_.rows()) return;
    const Index grown = std::max(size, l_.rows() + l_.rows() / 2 + 64);
    MatrixXd bigger(grown, grown);
    const Index r = toIndex(members_.size());
    bigger.topLeftCorner(r, r) = l_.topLeftCorner(r, r);
    l_.swap(bigger);
  }

  const Constraints& all_;
  std::vector<glm::dvec3> axes_;
  Index k_;
  double lambda_;
  std::vector<std::size_t> anchors_;
  Eigen::FullPivLU<MatrixXd> psLu_;
  MatrixXd psInvT_;      // P_S⁻ᵀ
  Eigen::Matrix4d ass_;  // A_SS, padded with zeros
  Eigen::Vector4d ys_;   // y_S, padded with zeros
  std::vector<std::size_t> members_;
  std::vector<Point> points_;
  MatrixXd l_;
  double minDiag_ = std::numeric_limits<double>::infinity();
  double maxDiag_ = 0.0;
};

}  // namespace

RbfFit solveRbf(std::span<const glm::dvec3> points, std::span<const double> values,
                const RbfOptions& options) {
  singleThreadedBlas();
  const Prepared p = prepare(points, values, options);
  RbfFit fit =
      assemble(points, p.frame, p.constraints, fitNormalised(p.constraints, options), options);
  fit.mergedPoints = p.merged;
  fit.residual = maxOf(residuals(fit, points, values));
  return fit;
}

RbfFit solveRbf(std::span<const glm::dvec3> points, std::span<const double> values,
                RbfSolver solver, double regularisation) {
  RbfOptions options;
  options.solver = solver;
  options.regularisation = regularisation;
  return solveRbf(points, values, options);
}

namespace {

// The greedy loop refitting every round (the fallback of the incremental one).
RbfFit greedyRefit(std::span<const glm::dvec3> points, std::span<const double> values,
                   double tolerance, const RbfGreedyOptions& options, const Prepared& p) {
  const std::size_t l = p.constraints.u.size();
  const std::size_t cap = options.maxCentres == 0 ? l : std::min(options.maxCentres, l);
  std::vector<std::size_t> chosen = farthestPointSample(
      p.constraints.u, std::max<std::size_t>(1, std::min(options.initialCentres, cap)));
  std::vector<bool> inFit(l, false);
  for (std::size_t i : chosen) inFit[i] = true;

  bool dense = false;
  for (int round = 1;; ++round) {
    const Constraints c = subset(p.constraints, chosen);
    RbfFit fit = assemble(points, p.frame, c, fitNormalised(c, options.fit), options.fit);
    const std::vector<double> r = residuals(fit, points, values);
    // the constraints (merged representatives) still above tolerance, worst first
    std::vector<std::pair<double, std::size_t>> worst;
    for (std::size_t i = 0; i < l; ++i) {
      const double ri = r[p.constraints.source[i]];
      if (!inFit[i] && ri > tolerance) worst.emplace_back(ri, i);
    }
    const auto batch = static_cast<std::size_t>(
        std::max(32.0, options.growth * static_cast<double>(chosen.size())));
    const std::size_t add = std::min({worst.size(), batch, cap - chosen.size()});
    if (add == 0) {
      fit.mergedPoints = p.merged;
      fit.residual = maxOf(r);
      fit.method = std::string(dense ? "greedy, then dense " : "greedy ") + fit.method + " (" +
                   std::to_string(chosen.size()) + " of " + std::to_string(l) + " centres, " +
                   std::to_string(round) + " rounds)";
      return fit;
    }
    if (cap == l &&
        static_cast<double>(chosen.size() + add) > options.denseFraction * static_cast<double>(l)) {
      // more rounds would cost more than one dense solve of every point
      chosen.resize(l);
      std::iota(chosen.begin(), chosen.end(), std::size_t{0});
      std::fill(inFit.begin(), inFit.end(), true);
      dense = true;
      continue;
    }
    std::partial_sort(worst.begin(), worst.begin() + static_cast<std::ptrdiff_t>(add), worst.end(),
                      [](const auto& x, const auto& y) {
                        return x.first > y.first || (x.first == y.first && x.second < y.second);
                      });
    for (std::size_t j = 0; j < add; ++j) {
      chosen.push_back(worst[j].second);
      inFit[worst[j].second] = true;
    }
  }
}

// The points above tolerance not yet in the fit, worst first (ties by
// index), at most `add` of them.
std::vector<std::size_t> worstPoints(const std::vector<double>& r, const Prepared& p,
                                     const std::vector<bool>& inFit, double tolerance,
                                     std::size_t add) {
  std::vector<std::pair<double, std::size_t>> worst;
  for (std::size_t i = 0; i < inFit.size(); ++i) {
    const double ri = r[p.constraints.source[i]];
    if (!inFit[i] && ri > tolerance) worst.emplace_back(ri, i);
  }
  add = std::min(add, worst.size());
  std::partial_sort(worst.begin(), worst.begin() + static_cast<std::ptrdiff_t>(add), worst.end(),
                    [](const auto& x, const auto& y) {
                      return x.first > y.first || (x.first == y.first && x.second < y.second);
                    });
  std::vector<std::size_t> out(add);
  for (std::size_t j = 0; j < add; ++j) out[j] = worst[j].second;
  return out;
}

// Distances² (normalised units) from every constraint to its nearest centre,
// kept as centres are added.
struct NearestCentre {
  std::vector<double> d2;
  void add(const Constraints& c, std::size_t centre) {
    const glm::dvec3 x = c.u[centre];
    for (std::size_t i = 0; i < d2.size(); ++i) {
      const glm::dvec3 d = c.u[i] - x;
      d2[i] = std::min(d2[i], glm::dot(d, d));
    }
  }
  void grow(const Constraints& c, std::span<const std::size_t> centres) {
    while (d2.size() < c.u.size()) d2.push_back(std::numeric_limits<double>::infinity());
    for (const std::size_t j : centres) add(c, j);
  }
};

// Up to `add` points above tolerance not yet in the fit, by farthest-point
// order among them from the centres (and the points picked before them):
// worst-first picks cluster where the residual peaks, so neighbouring picks
// fix the same error twice; spread picks cover the set with fewer centres.
// Ties by index. `nearest` gains the picks.
std::vector<std::size_t> spreadPoints(const std::vector<double>& r, const Prepared& p,
                                      const std::vector<bool>& inFit, double tolerance,
                                      std::size_t add, NearestCentre& nearest) {
  std::vector<std::size_t> candidates;
  for (std::size_t i = 0; i < inFit.size(); ++i)
    if (!inFit[i] && r[p.constraints.source[i]] > tolerance) candidates.push_back(i);
  std::vector<std::size_t> out;
  while (out.size() < add && out.size() < candidates.size()) {
    std::size_t best = candidates.size();
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      const double d = nearest.d2[candidates[k]];
      if (d > 0.0 && (best == candidates.size() || d > nearest.d2[candidates[best]])) best = k;
    }
    if (best == candidates.size()) break;  // the rest coincide with centres
    out.push_back(candidates[best]);
    nearest.add(p.constraints, candidates[best]);
  }
  return out;
}

}  // namespace

struct RbfGreedySolver::State {
  std::vector<glm::dvec3> points;  // every input point, extensions appended
  std::vector<double> values;
  double tolerance;
  RbfGreedyOptions options;
  Prepared p;
  std::optional<IncrementalFit> inc;  // empty: the refit path ran (no extension)
  std::vector<bool> inFit;            // per constraint (merged representative)
  NearestCentre nearest;              // for RbfGreedySelection::Spread
  RbfFit fit;
  int rounds = 0;

  // Rounds until no point is above tolerance (or the cap): `batch` first.
  // False when the incremental factor failed.
  bool run(std::vector<std::size_t> batch) {
    const std::size_t l = p.constraints.u.size();
    const std::size_t cap = options.maxCentres == 0 ? l : std::min(options.maxCentres, l);
    for (;;) {
      ++rounds;
      if (!inc->add(batch)) return false;
      const NormalisedFit nf = inc->solve();
      if (!nf.v.allFinite() || !nf.c.allFinite()) return false;
      const Constraints c = subset(p.constraints, inc->order());
      fit = assemble(points, p.frame, c, nf, options.fit);
      const std::vector<double> r = residuals(fit, points, values);
      const std::size_t centres = inc->anchors().size() + inc->size();
      const auto grow =
          static_cast<std::size_t>(std::max(32.0, options.growth * static_cast<double>(centres)));
      batch = select(r, std::min(grow, cap - std::min(cap, centres)));
      if (batch.empty()) {
        fit.mergedPoints = p.merged;
        fit.residual = maxOf(r);
        fit.method = "greedy " + fit.method + " (" + std::to_string(centres) + " of " +
                     std::to_string(l) + " centres, " + std::to_string(rounds) + " rounds)";
        return true;
      }
      for (std::size_t i : batch) inFit[i] = true;
    }
  }

  std::vector<std::size_t> select(const std::vector<double>& r, std::size_t add) {
    if (options.selection == RbfGreedySelection::Worst)
      return worstPoints(r, p, inFit, tolerance, add);
    nearest.grow(p.constraints, {});
    return spreadPoints(r, p, inFit, tolerance, add, nearest);
  }

  void refit() {
    inc.reset();
    fit = greedyRefit(points, values, tolerance, options, p);
  }
};

RbfGreedySolver::RbfGreedySolver(std::span<const glm::dvec3> points, std::span<const double> values,
                                 double tolerance, const RbfGreedyOptions& options)
    : state_(std::make_unique<State>()) {
  singleThreadedBlas();
  if (!(tolerance >= 0.0) || !std::isfinite(tolerance))
    throw Error("rbf: greedy tolerance must be finite and >= 0 (got " + num(tolerance) + ")");
  if (!(options.growth > 0.0) || !std::isfinite(options.growth) || !(options.denseFraction >= 0.0))
    throw Error("rbf: greedy growth must be finite and > 0, denseFraction >= 0");
  State& st = *state_;
  st.points.assign(points.begin(), points.end());
  st.values.assign(values.begin(), values.end());
  st.tolerance = tolerance;
  st.options = options;
  st.p = prepare(points, values, options.fit);
  const std::size_t l = st.p.constraints.u.size();
  const std::size_t cap = options.maxCentres == 0 ? l : std::min(options.maxCentres, l);
  st.inc.emplace(st.p.constraints, polynomialAxes(st.p.constraints.u, options.fit.flatness),
                 options.fit.regularisation);
  if (!options.incremental || !st.inc->chooseAnchors() || cap < st.inc->anchors().size()) {
    st.refit();
    return;
  }
  st.inFit.assign(l, false);
  for (std::size_t i : st.inc->anchors()) st.inFit[i] = true;
  std::vector<std::size_t> batch;
  const std::size_t first = std::max<std::size_t>(1, std::min(options.initialCentres, cap));
  std::vector<double> sampled;  // squared distances to the nearest pick
  const std::vector<std::size_t> picks = farthestPointSample(st.p.constraints.u, first, &sampled);
  bool capped = false;  // a pick the cap left out
  for (std::size_t i : picks) {
    if (st.inFit[i]) continue;  // an anchor
    if (st.inc->anchors().size() + batch.size() >= cap) {
      capped = true;
      continue;
    }
    st.inFit[i] = true;
    batch.push_back(i);
  }
  if (options.selection == RbfGreedySelection::Spread) {
    // the centres so far are the anchors and the picks (all of them, unless
    // the cap dropped some): nearest distances from the sample's own
    if (!capped) {
      st.nearest.d2 = std::move(sampled);
      for (const std::size_t j : st.inc->anchors()) st.nearest.add(st.p.constraints, j);
    } else {
      st.nearest.grow(st.p.constraints, st.inc->anchors());
      for (const std::size_t i : batch) st.nearest.add(st.p.constraints, i);
    }
  }
  if (!st.run(std::move(batch))) st.refit();
}

RbfGreedySolver::~RbfGreedySolver() = default;

const RbfFit& RbfGreedySolver::fit() const {
  return state_->fit;
}

bool RbfGreedySolver::extend(std::span<const glm::dvec3> points, std::span<const double> values) {
  State& st = *state_;
  if (!st.inc) return false;
  validateInput(points, values, st.options.fit);
  // normalised with the first solve's frame; a point within the merge
  // distance of one already there would need merging: refused
  std::vector<glm::dvec3> u(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    u[i] = (points[i] - st.p.frame.centre) / st.p.frame.scale;
  const double tol = st.options.fit.mergeDistance;
  for (std::size_t i = 0; i < u.size(); ++i) {
    for (const glm::dvec3& q : st.p.constraints.u)
      if (glm::length(u[i] - q) <= tol) return false;
    for (std::size_t j = 0; j < i; ++j)
      if (glm::length(u[i] - u[j]) <= tol) return false;
  }
  // Keep everything needed to restore the solver if the factor fails.
  for (std::size_t i = 0; i < points.size(); ++i) {
    st.p.constraints.u.push_back(u[i]);
    st.p.constraints.y.push_back(values[i]);
    st.p.constraints.source.push_back(st.points.size());
    st.points.push_back(points[i]);
    st.values.push_back(values[i]);
    st.inFit.push_back(false);
  }
  // the new points join as candidates: the first round adds the worst of them
  const std::vector<double> r = residuals(st.fit, st.points, st.values);
  const std::size_t l = st.p.constraints.u.size();
  const std::size_t cap = st.options.maxCentres == 0 ? l : std::min(st.options.maxCentres, l);
  const std::size_t centres = st.inc->anchors().size() + st.inc->size();
  const auto grow =
      static_cast<std::size_t>(std::max(32.0, st.options.growth * static_cast<double>(centres)));
  std::vector<std::size_t> batch = st.select(r, std::min(grow, cap - std::min(cap, centres)));
  for (std::size_t i : batch) st.inFit[i] = true;
  if (batch.empty()) {
    st.fit.residual = maxOf(r);
    return true;
  }
  if (!st.run(std::move(batch))) st.refit();
  return true;
}

RbfFit solveRbfGreedy(std::span<const glm::dvec3> points, std::span<const double> values,
                      double tolerance, const RbfGreedyOptions& options) {
  return RbfGreedySolver(points, values, tolerance, options).fit();
}

std::vector<double> evaluateRbf(const RbfFit& fit, std::span<const glm::dvec3> x) {
  const std::size_t n = fit.centres.size();
  std::vector<double> cx(n), cy(n), cz(n);
  for (std::size_t j = 0; j < n; ++j) {
    cx[j] = fit.centres[j].x;
    cy[j] = fit.centres[j].y;
    cz[j] = fit.centres[j].z;
  }
  std::vector<double> out(x.size());
  detail::rbfSums(cx.data(), cy.data(), cz.data(), fit.weights.data(), n, x, out);
  const glm::dvec3 slope(fit.polyCentred.y, fit.polyCentred.z, fit.polyCentred.w);
  for (std::size_t i = 0; i < x.size(); ++i)
    out[i] = out[i] + fit.polyCentred.x + glm::dot(slope, x[i] - fit.centre);
  return out;
}

double evaluateRbf(const RbfFit& fit, glm::dvec3 x) {
  double sum = 0.0;
  for (std::size_t i = 0; i < fit.centres.size(); ++i)
    sum += fit.weights[i] * glm::length(x - fit.centres[i]);
  const glm::dvec3 d = x - fit.centre;
  return sum + fit.polyCentred.x +
         glm::dot(glm::dvec3(fit.polyCentred.y, fit.polyCentred.z, fit.polyCentred.w), d);
}

}  // namespace locshade::edit
