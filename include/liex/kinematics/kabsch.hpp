// Weighted rigid alignment (Kabsch / Umeyama without scale) and small rotation helpers used to
// initialise pose fitting.
#pragma once

#include <cmath>

#include <Eigen/Core>

#include "liex/lie/se3.hpp"
#include "liex/linalg/rotation_fit.hpp"
#include "liex/linalg/symmetric_eigen.hpp"

namespace liex {

/// The rotation R minimising Σ w‖R a − b‖² given the cross-covariance H = Σ w a bᵀ (a, b already
/// centred when a translation is also wanted). Proper rotation (det = +1).
template <class S>
Eigen::Matrix<S, 3, 3> kabsch_rotation(const Eigen::Matrix<S, 3, 3>& h) {
  return rotation_maximising_trace<S>(h).toRotationMatrix();
}

/// The smallest rotation taking direction a to direction b (any non-zero lengths).
template <class S>
Eigen::Matrix<S, 3, 3> rotation_between(const Eigen::Matrix<S, 3, 1>& a, const Eigen::Matrix<S, 3, 1>& b) {
  return quaternion_between<S>(a, b).toRotationMatrix();
}

/// Accumulates weighted point pairs (a_i ↦ b_i) and returns the rigid motion g minimising
/// Σ w_i ‖g a_i − b_i‖². Sums are kept in double.
template <class S>
class RigidAlignment {
 public:
  using Vector3 = Eigen::Matrix<S, 3, 1>;

  void clear() { *this = RigidAlignment(); }
  void add(const Vector3& a, const Vector3& b, S w = S(1)) {
    const Eigen::Vector3d ad = a.template cast<double>(), bd = b.template cast<double>();
    const double wd = static_cast<double>(w);
    sw_ += wd;
    sa_ += wd * ad;
    sb_ += wd * bd;
    sab_ += wd * ad * bd.transpose();
    saa_ += wd * ad * ad.transpose();
    ++n_;
  }
  int count() const { return n_; }

  /// Eigenvalues (ascending) of the weighted covariance of the a points: their spread per axis.
  Eigen::Vector3d source_spread() const {
    if (sw_ <= 0.0) return Eigen::Vector3d::Zero();
    const Eigen::Vector3d ma = sa_ / sw_;
    const Eigen::Matrix3d c = saa_ / sw_ - ma * ma.transpose();
    return symmetric_eigen<double, 3>(c).values;
  }

  /// Whether the a points determine a rotation (at least 3 points, not collinear).
  bool well_posed(double rel_tol = 1e-6) const {
    if (n_ < 3) return false;
    const Eigen::Vector3d e = source_spread();
    return e(2) > 0.0 && e(1) > rel_tol * e(2);
  }

  SE3<S> solve() const {
    const Eigen::Vector3d ma = sa_ / sw_, mb = sb_ / sw_;
    const Eigen::Matrix3d h = sab_ - sw_ * ma * mb.transpose();
    const Eigen::Matrix3d r = kabsch_rotation<double>(h);
    const Eigen::Vector3d t = mb - r * ma;
    return SE3<S>(SO3<S>::from_matrix(r.cast<S>()), t.cast<S>());
  }

 private:
  double sw_ = 0.0;
  Eigen::Vector3d sa_ = Eigen::Vector3d::Zero(), sb_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sab_ = Eigen::Matrix3d::Zero(), saa_ = Eigen::Matrix3d::Zero();
  int n_ = 0;
};

}  // namespace liex
