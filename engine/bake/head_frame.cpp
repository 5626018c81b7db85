#include "bake/head_frame.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace locshade::bake {
namespace {

bool finite(glm::dvec3 v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

struct Matrix3 {
  double m[3][3] = {};
};

// Eigen-decomposition of a symmetric 3x3 matrix by cyclic Jacobi rotations:
// the eigenvalues ascending and their unit eigenvectors (columns of `vectors`).
struct Eigen3 {
  double values[3] = {};
  Matrix3 vectors;
};

Eigen3 symmetricEigen(Matrix3 in) {
  double(&a)[3][3] = in.m;
  Matrix3 rot;
  double(&v)[3][3] = rot.m;
  for (int i = 0; i < 3; ++i) v[i][i] = 1.0;
  for (int sweep = 0; sweep < 50; ++sweep) {
    const double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
    if (off < 1e-30) break;
    for (int p = 0; p < 2; ++p) {
      for (int q = p + 1; q < 3; ++q) {
        if (a[p][q] == 0.0) continue;
        // the rotation that zeroes a[p][q] (Golub and Van Loan, 8.5.2)
        const double theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
        const double t =
            (theta >= 0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1));
        const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
        for (int k = 0; k < 3; ++k) {
          const double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (int k = 0; k < 3; ++k) {
          const double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 3; ++k) {
          const double vkp = v[k][p], vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq;
          v[k][q] = s * vkp + c * vkq;
        }
      }
    }
  }
  int order[3] = {0, 1, 2};
  std::sort(order, order + 3, [&](int i, int j) { return a[i][i] < a[j][j]; });
  Eigen3 out;
  for (int i = 0; i < 3; ++i) {
    out.values[i] = a[order[i]][order[i]];
    for (int k = 0; k < 3; ++k) out.vectors.m[k][i] = v[k][order[i]];
  }
  return out;
}

}  // namespace

std::optional<HeadFrame> orthonormalFrame(glm::dvec3 forward, glm::dvec3 up) {
  if (!finite(forward) || !finite(up) || glm::length(up) == 0.0 || glm::length(forward) == 0.0)
    return std::nullopt;
  const glm::dvec3 u = glm::normalize(up);
  const glm::dvec3 f = forward - glm::dot(forward, u) * u;
  // sin 3 degrees: a forward this close to up gives no horizontal direction
  if (glm::length(f) < 0.05 * glm::length(forward)) return std::nullopt;
  HeadFrame frame;
  frame.up = u;
  frame.forward = glm::normalize(f);
  frame.right = glm::cross(frame.forward, frame.up);
  return frame;
}

glm::dvec3 towardsLight(const HeadFrame& head, double angle, int side, double elevation) {
  const glm::dvec3 horizontal =
      std::cos(angle) * head.forward + double(side) * std::sin(angle) * head.right;
  return std::cos(elevation) * horizontal + std::sin(elevation) * head.up;
}

double elevationOf(const HeadFrame& head, glm::dvec3 towards) {
  return std::asin(std::clamp(glm::dot(glm::normalize(towards), head.up), -1.0, 1.0));
}

std::optional<glm::dvec3> planeNormal(std::span<const glm::dvec3> points, glm::dvec3 hint) {
  if (points.size() < 3) return std::nullopt;
  glm::dvec3 centre(0.0);
  for (const glm::dvec3& p : points) centre += p;
  centre /= double(points.size());
  Matrix3 covariance;
  for (const glm::dvec3& p : points) {
    const glm::dvec3 d = p - centre;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) covariance.m[r][c] += d[r] * d[c];
  }
  const Eigen3 eigen = symmetricEigen(covariance);
  const double(&values)[3] = eigen.values;
  const double(&vectors)[3][3] = eigen.vectors.m;
  // Points on one line (or one point) span no plane: the middle extent is
  // nothing next to the largest (unit vectors: the largest is at most ~n).
  if (!(values[1] > 1e-8 * std::max(values[2], 1e-300))) return std::nullopt;
  glm::dvec3 normal{vectors[0][0], vectors[1][0], vectors[2][0]};
  normal = glm::normalize(normal);
  double side = glm::dot(normal, hint);
  if (std::abs(side) < 1e-9) side = glm::dot(normal, centre);
  return side < 0.0 ? -normal : normal;
}

}  // namespace locshade::bake
