// Left-invariant Brownian motion on SE(3) (paper Eqs. brownianMotion and brownianMotionGeodesic).
//
//   g((k+1)δ) = g(kδ)·exp(√δ Σᵢ ξₖⁱ ∂ᵢ),  ξₖ ~ N(0, C), C ∈ R⁶ˣ⁶ (twist order (ω, ν));
//   between samples, g(t) = g(kδ)·exp((t − kδ)/√δ · Σᵢ ξₖⁱ ∂ᵢ) for t ∈ (kδ, (k+1)δ).
#pragma once

#include <cmath>
#include <stdexcept>
#include <vector>

#include "liex/lie/se3.hpp"
#include "liex/linalg/symmetric_eigen.hpp"
#include "liex/util/random.hpp"

namespace liex {

template <class S>
class BrownianMotionSE3 {
 public:
  using Matrix6 = Eigen::Matrix<S, 6, 6>;
  using Tangent = Twist<S>;

  /// `covariance` must be symmetric positive semi-definite (singular is fine: zero rows freeze DoFs);
  /// `step` δ > 0. Throws std::invalid_argument otherwise.
  BrownianMotionSE3(const Matrix6& covariance, S step) : covariance_(covariance), step_(step) {
    if (!(step > S(0))) throw std::invalid_argument("BrownianMotionSE3: step must be > 0");
    if (!covariance.allFinite() || !covariance.isApprox(covariance.transpose(), S(1e-6)))
      throw std::invalid_argument("BrownianMotionSE3: covariance must be finite and symmetric");
    const auto eig = symmetric_eigen<S, 6>(covariance);
    const auto& lambda = eig.values;
    if (lambda.minCoeff() < -S(1e-6) * std::max(S(1), lambda.maxCoeff()))
      throw std::invalid_argument("BrownianMotionSE3: covariance is not positive semi-definite");
    // C = L Lᵀ with L = V·sqrt(Λ)·Vᵀ, the symmetric square root: it works for singular C, where a
    // Cholesky factor would not, and does not depend on the order or signs of the eigenvectors, so
    // a diagonal C = diag(σ²) gives ξᵢ = σᵢ zᵢ exactly.
    factor_ = eig.vectors * lambda.cwiseMax(S(0)).cwiseSqrt().asDiagonal() * eig.vectors.transpose();
    sqrt_step_ = std::sqrt(step);
  }

  const Matrix6& covariance() const { return covariance_; }
  S step() const { return step_; }

  /// One ξₖ ~ N(0, C).
  template <class Gen>
  Tangent sample_increment(Gen& gen) const {
    Tangent z;
    for (int i = 0; i < 6; ++i) z(i) = standard_normal<S>(gen);
    return factor_ * z;
  }

  /// One step of the walk from g(kδ) with the given ξₖ.
  SE3<S> advance(const SE3<S>& g, const Tangent& xi) const { return g * SE3<S>::exp(sqrt_step_ * xi); }

  /// One step of the walk, drawing ξₖ from `gen`.
  template <class Gen>
  SE3<S> step(const SE3<S>& g, Gen& gen) const {
    return advance(g, sample_increment(gen));
  }

  /// Eq. brownianMotionGeodesic: the point at time kδ + τ, τ ∈ [0, δ], after g(kδ) with increment ξₖ.
  SE3<S> interpolate(const SE3<S>& g_k, const Tangent& xi, S tau) const {
    return g_k * SE3<S>::exp((tau / sqrt_step_) * xi);
  }

 private:
  Matrix6 covariance_;
  Matrix6 factor_;
  S step_;
  S sqrt_step_;
};

/// A sampled Brownian path: the samples g(kδ) and their increments, continuous in time through the
/// geodesic interpolation of Eq. brownianMotionGeodesic.
template <class S>
class BrownianPath {
 public:
  template <class Gen>
  BrownianPath(const BrownianMotionSE3<S>& motion, const SE3<S>& start, int steps, Gen& gen)
      : motion_(motion) {
    if (steps < 0) throw std::invalid_argument("BrownianPath: negative step count");
    samples_.reserve(static_cast<std::size_t>(steps) + 1);
    increments_.reserve(static_cast<std::size_t>(steps));
    samples_.push_back(start);
    for (int k = 0; k < steps; ++k) {
      increments_.push_back(motion.sample_increment(gen));
      samples_.push_back(motion.advance(samples_.back(), increments_.back()));
    }
  }

  int steps() const { return static_cast<int>(increments_.size()); }
  const std::vector<SE3<S>>& samples() const { return samples_; }
  const std::vector<Twist<S>>& increments() const { return increments_; }

  /// g(t) for t ∈ [0, steps·δ] (clamped to that range).
  SE3<S> at(S t) const {
    const S delta = motion_.step();
    if (!(t > S(0))) return samples_.front();
    const S pos = t / delta;
    if (pos >= S(steps())) return samples_.back();
    const int k = static_cast<int>(std::floor(pos));
    return motion_.interpolate(samples_[static_cast<std::size_t>(k)],
                               increments_[static_cast<std::size_t>(k)], t - S(k) * delta);
  }

 private:
  BrownianMotionSE3<S> motion_;
  std::vector<SE3<S>> samples_;
  std::vector<Twist<S>> increments_;
};

}  // namespace liex
