// Closed-form rotation fits: the rotation that best maps one set of directions onto another, and
// the smallest rotation between two directions. Written on the quaternion of the rotation, so no
// SVD is needed (see symmetric_eigen.hpp for why liex avoids Eigen's general decompositions).
#pragma once

#include <cmath>
#include <limits>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "liex/linalg/symmetric_eigen.hpp"

namespace liex {

/// The unit quaternion q (w ≥ 0) of the proper rotation R that maximises tr(R H). With the
/// cross-covariance H = Σ w a bᵀ this is the R minimising Σ w ‖R a − b‖² (Kabsch); with H = Mᵀ it
/// is the rotation nearest to M in the Frobenius norm. Horn's method: q is the eigenvector of the
/// largest eigenvalue of the symmetric 4 × 4 matrix below, since tr(R(q) H) = qᵀ N(H) q for unit q.
/// Unique when H has rank ≥ 2; otherwise one of the maximisers. Computed in double; NaN → NaN.
template <class S>
Eigen::Quaternion<S> rotation_maximising_trace(const Eigen::Matrix<S, 3, 3>& h_in) {
  const Eigen::Matrix3d h = h_in.template cast<double>();
  const double sxx = h(0, 0), sxy = h(0, 1), sxz = h(0, 2);
  const double syx = h(1, 0), syy = h(1, 1), syz = h(1, 2);
  const double szx = h(2, 0), szy = h(2, 1), szz = h(2, 2);
  Eigen::Matrix4d n;
  n << sxx + syy + szz, syz - szy, szx - sxz, sxy - syx,
       syz - szy, sxx - syy - szz, sxy + syx, szx + sxz,
       szx - sxz, sxy + syx, -sxx + syy - szz, syz + szy,
       sxy - syx, szx + sxz, syz + szy, -sxx - syy + szz;
  const Eigen::Vector4d q = symmetric_eigen<double, 4>(n).vectors.col(3);
  const double sign = q(0) < 0.0 ? -1.0 : 1.0;
  Eigen::Quaterniond r(sign * q(0), sign * q(1), sign * q(2), sign * q(3));
  r.normalize();
  return r.template cast<S>();
}

/// The smallest rotation taking direction a to direction b (any non-zero lengths; identity when
/// either is zero). For opposite directions: the half turn about an axis perpendicular to a.
template <class S>
Eigen::Quaternion<S> quaternion_between(const Eigen::Matrix<S, 3, 1>& a_in, const Eigen::Matrix<S, 3, 1>& b_in) {
  const Eigen::Vector3d a = a_in.template cast<double>(), b = b_in.template cast<double>();
  const double na = a.norm(), nb = b.norm();
  if (!(na > 0.0) || !(nb > 0.0)) {
    if (std::isnan(na) || std::isnan(nb)) {
      const S nan = std::numeric_limits<S>::quiet_NaN();
      return Eigen::Quaternion<S>(nan, nan, nan, nan);
    }
    return Eigen::Quaternion<S>::Identity();
  }
  const Eigen::Vector3d u = a / na, v = b / nb;
  const double c = u.dot(v);
  Eigen::Quaterniond q;
  if (c < -1.0 + 1e-12) {
    // Opposite: any axis ⟂ u; take u × (the coordinate axis least aligned with u).
    int k = 0;
    for (int i = 1; i < 3; ++i)
      if (std::abs(u(i)) < std::abs(u(k))) k = i;
    const Eigen::Vector3d axis = u.cross(Eigen::Vector3d::Unit(k)).normalized();
    q = Eigen::Quaterniond(0.0, axis.x(), axis.y(), axis.z());
  } else {
    // q = (1 + cos θ, sin θ · axis), normalised: the half-angle quaternion of the rotation u → v.
    const Eigen::Vector3d w = u.cross(v);
    q = Eigen::Quaterniond(1.0 + c, w.x(), w.y(), w.z());
    q.normalize();
  }
  return q.template cast<S>();
}

}  // namespace liex
