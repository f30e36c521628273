// SO(3): rotations of 3D space, stored as a unit quaternion.
//
// Tangent vectors ω ∈ R³ (rotation about x, y, z = the paper's ∂1, ∂2, ∂3). exp is Rodrigues' formula
// evaluated through the quaternion (cos(θ/2), sin(θ/2)·ω/θ); log uses 2·atan2(|v|, w), which is exact
// near θ = 0 and near θ = π (no acos of a clamped cosine). Composition renormalises the quaternion,
// so any number of products stays on the group.
#pragma once

#include <cmath>
#include <limits>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "liex/lie/series.hpp"
#include "liex/linalg/rotation_fit.hpp"
#include "liex/util/random.hpp"

namespace liex {

template <class S>
class SO3 {
 public:
  using Scalar = S;
  static constexpr int DoF = 3;
  using Tangent = Eigen::Matrix<S, 3, 1>;
  using Point = Eigen::Matrix<S, 3, 1>;
  using Matrix = Eigen::Matrix<S, 3, 3>;
  using Quaternion = Eigen::Quaternion<S>;

  /// Identity rotation.
  SO3() : q_(Quaternion::Identity()) {}

  static SO3 identity() { return SO3(); }

  /// From a quaternion of any non-zero norm (it is normalised).
  static SO3 from_quaternion(const Quaternion& q) {
    SO3 r;
    r.q_ = q;
    r.normalize();
    return r;
  }

  /// From a 3×3 matrix: the nearest rotation in the Frobenius norm (the rotation factor of the polar
  /// decomposition, found as the R maximising tr(Rᵀ m)), so slightly non-orthogonal input is
  /// projected back onto the group. NaN input gives NaN.
  static SO3 from_matrix(const Matrix& m) {
    if (!m.allFinite()) return nan();
    return from_quaternion(rotation_maximising_trace<S>(Matrix(m.transpose())));
  }

  /// A rotation whose every coefficient is NaN (the result of NaN input).
  static SO3 nan() {
    SO3 r;
    const S n = std::numeric_limits<S>::quiet_NaN();
    r.q_ = Quaternion(n, n, n, n);
    return r;
  }

  /// Rotation by angle `a` (radians) about the x, y or z axis.
  static SO3 rot_x(S a) { return exp(Tangent(a, S(0), S(0))); }
  static SO3 rot_y(S a) { return exp(Tangent(S(0), a, S(0))); }
  static SO3 rot_z(S a) { return exp(Tangent(S(0), S(0), a)); }

  /// ω̂: the skew-symmetric matrix with ω̂ x = ω × x.
  static Matrix hat(const Tangent& w) {
    Matrix m;
    m << S(0), -w.z(), w.y(), w.z(), S(0), -w.x(), -w.y(), w.x(), S(0);
    return m;
  }

  /// The inverse of hat: reads the three independent entries of a skew-symmetric matrix
  /// (the antisymmetric part is used, so a nearly skew matrix gives its nearest ω).
  static Tangent vee(const Matrix& m) {
    return Tangent(S(0.5) * (m(2, 1) - m(1, 2)), S(0.5) * (m(0, 2) - m(2, 0)),
                   S(0.5) * (m(1, 0) - m(0, 1)));
  }

  /// exp: so(3) → SO(3) (Rodrigues).
  static SO3 exp(const Tangent& w) {
    using W = series::Wide<S>;
    const W theta = std::sqrt(static_cast<W>(w.squaredNorm()));
    const W half = W(0.5) * theta;
    const W k = W(0.5) * series::sinc(half);  // sin(θ/2)/θ
    SO3 r;
    r.q_ = Quaternion(static_cast<S>(std::cos(half)), static_cast<S>(k * W(w.x())),
                      static_cast<S>(k * W(w.y())), static_cast<S>(k * W(w.z())));
    return r;
  }

  /// log: SO(3) → so(3), with rotation angle in [0, π]. At exactly π the axis sign is arbitrary
  /// (both ±ω exponentiate to the same rotation).
  Tangent log() const {
    using W = series::Wide<S>;
    W w = q_.w();
    Eigen::Matrix<W, 3, 1> v = q_.vec().template cast<W>();
    if (w < W(0)) {
      w = -w;
      v = -v;
    }
    const W n = v.norm();
    // θ = 2·atan2(n, w); ω = θ·v/n. When w → 0 (θ → π) atan2 stays exact.
    const W factor = w > W(0) ? W(2) * series::atan2_over(n, w)
                              : (n > W(0) ? W(2) * std::atan2(n, w) / n : W(2) * (n + w));
    return (factor * v).template cast<S>();
  }

  /// Rotation angle θ = |log| in [0, π].
  S angle() const {
    using W = series::Wide<S>;
    const W n = q_.vec().template cast<W>().norm();
    return static_cast<S>(W(2) * std::atan2(n, std::abs(static_cast<W>(q_.w()))));
  }

  SO3 inverse() const {
    SO3 r;
    r.q_ = q_.conjugate();
    return r;
  }

  /// Composition (this ∘ other), renormalised.
  SO3 operator*(const SO3& other) const {
    SO3 r;
    r.q_ = q_ * other.q_;
    r.normalize();
    return r;
  }
  SO3& operator*=(const SO3& other) { return *this = *this * other; }

  /// Group action on a point: R x = x + 2w (v × x) + 2 v × (v × x) for q = (w, v).
  /// (Written out rather than Eigen's quaternion-vector product, whose SSE path for float reads
  /// past a 3-vector and trips GCC 12's -Warray-bounds.)
  Point operator*(const Point& x) const {
    const Point v = q_.vec();
    const Point c = S(2) * v.cross(x);
    return x + q_.w() * c + v.cross(c);
  }

  Matrix matrix() const { return q_.toRotationMatrix(); }
  const Quaternion& quaternion() const { return q_; }
  /// Ad_R = R on so(3).
  Matrix adjoint() const { return matrix(); }

  /// Projects the stored quaternion back onto the unit sphere (a no-op up to rounding).
  void normalize() {
    const S n = q_.norm();
    if (n > S(0)) q_.coeffs() /= n;
  }

  /// Left Jacobian J_l(ω) = I + (1 − cos θ)/θ² ω̂ + (θ − sin θ)/θ³ ω̂²; exp(ω + δ) ≈ exp(J_l δ)·exp(ω).
  /// It is also the matrix A of the SE(3) exponential.
  static Matrix left_jacobian(const Tangent& w) {
    using W = series::Wide<S>;
    const W theta = std::sqrt(static_cast<W>(w.squaredNorm()));
    const S b = static_cast<S>(series::one_minus_cos_over_sq(theta));
    const S c = static_cast<S>(series::theta_minus_sin_over_cube(theta));
    const Matrix h = hat(w);
    return Matrix::Identity() + b * h + c * h * h;
  }
  /// J_l(ω)⁻¹ = I − ω̂/2 + (1 − (θ/2)cot(θ/2))/θ² ω̂² (valid for θ < 2π).
  static Matrix left_jacobian_inverse(const Tangent& w) {
    using W = series::Wide<S>;
    const W theta = std::sqrt(static_cast<W>(w.squaredNorm()));
    const S d = static_cast<S>(series::inv_left_jacobian_coeff(theta));
    const Matrix h = hat(w);
    return Matrix::Identity() - S(0.5) * h + d * h * h;
  }
  /// Right Jacobian J_r(ω) = J_l(−ω); exp(ω + δ) ≈ exp(ω)·exp(J_r δ).
  static Matrix right_jacobian(const Tangent& w) { return left_jacobian(-w); }
  static Matrix right_jacobian_inverse(const Tangent& w) { return left_jacobian_inverse(-w); }

  /// A uniformly distributed rotation (Shoemake's method).
  template <class Gen>
  static SO3 sample_uniform(Gen& gen) {
    const double u1 = uniform01(gen), u2 = uniform01(gen), u3 = uniform01(gen);
    const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
    const double two_pi = 2.0 * std::numbers::pi;
    return from_quaternion(Quaternion(static_cast<S>(b * std::cos(two_pi * u3)),
                                      static_cast<S>(a * std::sin(two_pi * u2)),
                                      static_cast<S>(a * std::cos(two_pi * u2)),
                                      static_cast<S>(b * std::sin(two_pi * u3))));
  }

  template <class T>
  SO3<T> cast() const {
    return SO3<T>::from_quaternion(q_.template cast<T>());
  }

  /// Same rotation within `tol` (q and −q are the same rotation).
  bool is_approx(const SO3& other, S tol) const {
    return (q_.coeffs() - other.q_.coeffs()).norm() <= tol ||
           (q_.coeffs() + other.q_.coeffs()).norm() <= tol;
  }

 private:
  Quaternion q_;
};

using SO3f = SO3<float>;
using SO3d = SO3<double>;

}  // namespace liex
