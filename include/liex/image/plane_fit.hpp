// Planes in the camera frame and robust plane fitting (RANSAC + least-squares refinement), used to
// model a background such as the arena floor or a table under the object.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "liex/linalg/symmetric_eigen.hpp"
#include "liex/util/random.hpp"

namespace liex {

/// The plane normal·p + offset = 0, with a unit normal. Planes built here are oriented towards the
/// camera: the camera centre (origin) has signed distance offset > 0, so points in front of the plane
/// (between it and the camera) have positive signed distance, points behind it negative.
struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d(0, 0, -1);
  double offset = 0.0;

  double signed_distance(const Eigen::Vector3d& p) const { return normal.dot(p) + offset; }

  /// Flips the plane so that the camera centre lies on its positive side.
  void orient_towards_camera() {
    if (offset < 0.0) {
      normal = -normal;
      offset = -offset;
    }
  }

  /// The fronto-parallel plane z = depth (depth > 0), oriented towards the camera.
  static Plane at_depth(double depth) { return {Eigen::Vector3d(0, 0, -1), depth}; }
};

/// Least-squares plane (smallest principal axis of the points' covariance) of ≥ 3 points, oriented
/// towards the camera. Throws std::invalid_argument for fewer than 3 points.
inline Plane fit_plane_least_squares(std::span<const Eigen::Vector3d> points) {
  if (points.size() < 3)
    throw std::invalid_argument("fit_plane_least_squares: need at least 3 points, got " +
                                std::to_string(points.size()));
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= double(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points) cov.noalias() += (p - mean) * (p - mean).transpose();
  const auto eig = symmetric_eigen<double, 3>(cov);  // eigenvalues ascending
  Plane plane{eig.vectors.col(0).normalized(), 0.0};
  plane.offset = -plane.normal.dot(mean);
  plane.orient_towards_camera();
  return plane;
}

struct PlaneFitOptions {
  int iterations = 200;       ///< RANSAC hypotheses
  double threshold = 5.0;     ///< inlier distance (mm)
  double min_inlier_fraction = 0.3;  ///< fail when the best plane explains fewer of the points
  int refinements = 2;        ///< least-squares refits on the inliers of the current plane
  std::uint64_t seed = 1;     ///< RANSAC sampling stream (deterministic)
};

struct PlaneFit {
  Plane plane;
  std::size_t inliers = 0;  ///< points within `threshold` of the final plane
  double rms = 0.0;         ///< RMS distance of those inliers (mm)
};

/// RANSAC plane through `points` (random 3-point hypotheses scored by inlier count), then refined by
/// least squares on its inliers. Deterministic for a given seed. Throws std::runtime_error when there
/// are fewer than 3 points or no plane explains min_inlier_fraction of them. `scratch` holds the
/// inliers during refinement (pass one kept across frames to avoid reallocating).
inline PlaneFit fit_plane_ransac(std::span<const Eigen::Vector3d> points, const PlaneFitOptions& o,
                                 std::vector<Eigen::Vector3d>& scratch) {
  const std::size_t n = points.size();
  if (n < 3) throw std::runtime_error("fit_plane_ransac: need at least 3 points, got " + std::to_string(n));
  Rng rng = make_stream(o.seed, 0x706c616e65ULL);  // "plane"
  const auto count_inliers = [&](const Plane& pl) {
    std::size_t c = 0;
    for (const auto& p : points) c += std::abs(pl.signed_distance(p)) <= o.threshold ? 1u : 0u;
    return c;
  };
  Plane best;
  std::size_t best_count = 0;
  for (int it = 0; it < o.iterations; ++it) {
    const auto i = uniform_index(rng, n), j = uniform_index(rng, n), k = uniform_index(rng, n);
    if (i == j || j == k || i == k) continue;
    const Eigen::Vector3d nrm = (points[j] - points[i]).cross(points[k] - points[i]);
    const double len = nrm.norm();
    if (!(len > 1e-9)) continue;  // collinear sample
    Plane pl{nrm / len, 0.0};
    pl.offset = -pl.normal.dot(points[i]);
    const std::size_t c = count_inliers(pl);
    if (c > best_count) {
      best_count = c;
      best = pl;
    }
  }
  if (best_count < 3 || double(best_count) < o.min_inlier_fraction * double(n))
    throw std::runtime_error("fit_plane_ransac: no plane explains " + std::to_string(o.min_inlier_fraction * 100.0) +
                             "% of " + std::to_string(n) + " points within " + std::to_string(o.threshold) +
                             " mm (best: " + std::to_string(best_count) + " inliers)");
  best.orient_towards_camera();
  std::vector<Eigen::Vector3d>& inl = scratch;
  for (int r = 0; r < o.refinements; ++r) {
    inl.clear();
    for (const auto& p : points)
      if (std::abs(best.signed_distance(p)) <= o.threshold) inl.push_back(p);
    if (inl.size() < 3) break;
    best = fit_plane_least_squares(inl);
  }
  PlaneFit fit{best, 0, 0.0};
  double ss = 0.0;
  for (const auto& p : points) {
    const double dist = best.signed_distance(p);
    if (std::abs(dist) <= o.threshold) {
      ++fit.inliers;
      ss += dist * dist;
    }
  }
  fit.rms = fit.inliers > 0 ? std::sqrt(ss / double(fit.inliers)) : 0.0;
  return fit;
}

inline PlaneFit fit_plane_ransac(std::span<const Eigen::Vector3d> points, const PlaneFitOptions& o = {}) {
  std::vector<Eigen::Vector3d> scratch;
  return fit_plane_ransac(points, o, scratch);
}

}  // namespace liex
