// In-place dense Cholesky factorisation A = L Lᵀ of a small symmetric positive-definite matrix and
// the solve A x = b, with storage sized once (no allocation per solve at a fixed size). Used for the
// damped normal equations of Levenberg–Marquardt, which are positive definite by construction;
// a written-out loop compiles in a fraction of the time of Eigen's blocked LLT/LDLT kernels.
#pragma once

#include <cmath>
#include <limits>

#include <Eigen/Core>

namespace liex {

template <class S>
class DenseCholesky {
 public:
  using Matrix = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<S, Eigen::Dynamic, 1>;

  DenseCholesky() = default;
  explicit DenseCholesky(int n) : l_(n, n) {}

  /// Factorises `a` (only its lower triangle is read). False when a pivot is not positive and
  /// finite, i.e. `a` is not (numerically) positive definite; solve() then gives NaN.
  bool compute(const Matrix& a) {
    const Eigen::Index n = a.rows();
    if (l_.rows() != n || l_.cols() != n) l_.resize(n, n);
    ok_ = true;
    for (Eigen::Index j = 0; j < n; ++j) {
      S d = a(j, j);
      for (Eigen::Index k = 0; k < j; ++k) d -= l_(j, k) * l_(j, k);
      if (!(d > S(0)) || !std::isfinite(static_cast<double>(d))) {
        ok_ = false;
        return false;
      }
      const S ljj = std::sqrt(d);
      l_(j, j) = ljj;
      for (Eigen::Index i = j + 1; i < n; ++i) {
        S s = a(i, j);
        for (Eigen::Index k = 0; k < j; ++k) s -= l_(i, k) * l_(j, k);
        l_(i, j) = s / ljj;
      }
    }
    return true;
  }

  /// x = A⁻¹ b (forward then back substitution); x may not alias b.
  void solve(const Vector& b, Vector& x) const {
    const Eigen::Index n = l_.rows();
    if (x.size() != n) x.resize(n);
    if (!ok_) {
      x.setConstant(std::numeric_limits<S>::quiet_NaN());
      return;
    }
    for (Eigen::Index i = 0; i < n; ++i) {  // L y = b
      S s = b(i);
      for (Eigen::Index k = 0; k < i; ++k) s -= l_(i, k) * x(k);
      x(i) = s / l_(i, i);
    }
    for (Eigen::Index i = n - 1; i >= 0; --i) {  // Lᵀ x = y
      S s = x(i);
      for (Eigen::Index k = i + 1; k < n; ++k) s -= l_(k, i) * x(k);
      x(i) = s / l_(i, i);
    }
  }

 private:
  Matrix l_;
  bool ok_ = false;
};

}  // namespace liex
