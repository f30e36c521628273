// Allocation-free mean shift over D-dimensional votes (the RF baseline's aggregation of per-pixel
// votes, as in Shotton et al.'s joint proposals): a Gaussian kernel of bandwidth h, iterated from a
// seed until the step is below 1e-3·h. Points farther than 3h contribute nothing (the kernel there is
// below 1.2 %), which saves most exponentials.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

namespace liex::baseline {

template <int D>
using VotePoint = std::array<float, static_cast<std::size_t>(D)>;

/// Kernel density Σ exp(−‖p − x‖²/2h²) of `n` votes (contiguous, D floats each) at x.
template <int D>
double vote_density(const float* votes, int n, const VotePoint<D>& x, float h) {
  const float inv2h2 = 1.0f / (2.0f * h * h), cut = 9.0f * h * h;
  double density = 0.0;
  for (int i = 0; i < n; ++i) {
    const float* p = votes + static_cast<std::ptrdiff_t>(i) * D;
    float d2 = 0;
    for (int k = 0; k < D; ++k) d2 += (p[k] - x[static_cast<std::size_t>(k)]) * (p[k] - x[static_cast<std::size_t>(k)]);
    if (d2 < cut) density += std::exp(-d2 * inv2h2);
  }
  return density;
}

/// Mean shift from `x` (updated in place); returns the density at the converged point. When no vote
/// lies within 3h of the seed, x is left unchanged and 0 is returned.
template <int D>
double mean_shift_from(const float* votes, int n, VotePoint<D>& x, float h, int max_iterations) {
  const float inv2h2 = 1.0f / (2.0f * h * h), cut = 9.0f * h * h;
  for (int it = 0; it < max_iterations; ++it) {
    VotePoint<D> acc{};
    double wsum = 0.0;
    for (int i = 0; i < n; ++i) {
      const float* p = votes + static_cast<std::ptrdiff_t>(i) * D;
      float d2 = 0;
      for (int k = 0; k < D; ++k) d2 += (p[k] - x[static_cast<std::size_t>(k)]) * (p[k] - x[static_cast<std::size_t>(k)]);
      if (!(d2 < cut)) continue;
      const float w = std::exp(-d2 * inv2h2);
      for (int k = 0; k < D; ++k) acc[static_cast<std::size_t>(k)] += w * p[k];
      wsum += w;
    }
    if (!(wsum > 1e-12)) return 0.0;
    float move2 = 0;
    for (int k = 0; k < D; ++k) {
      const float next = static_cast<float>(acc[static_cast<std::size_t>(k)] / wsum);
      move2 += (next - x[static_cast<std::size_t>(k)]) * (next - x[static_cast<std::size_t>(k)]);
      x[static_cast<std::size_t>(k)] = next;
    }
    if (move2 < 1e-6f * h * h) break;
  }
  return vote_density<D>(votes, n, x, h);
}

/// Mean of the votes.
template <int D>
VotePoint<D> vote_mean(const float* votes, int n) {
  VotePoint<D> m{};
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < D; ++k) m[static_cast<std::size_t>(k)] += votes[static_cast<std::ptrdiff_t>(i) * D + k];
  if (n > 0)
    for (auto& v : m) v /= static_cast<float>(n);
  return m;
}

/// The densest mode of the votes: mean shift from the vote mean and from `seeds` votes spread
/// evenly over the list; the converged point of highest density wins (the earliest on ties).
/// Deterministic. `density` (optional) receives the winner's kernel density.
template <int D>
VotePoint<D> densest_vote_mode(const float* votes, int n, float h, int seeds, int max_iterations,
                               double* density = nullptr) {
  VotePoint<D> best = vote_mean<D>(votes, n);
  if (n == 0) {
    if (density) *density = 0.0;
    return best;
  }
  VotePoint<D> x = best;
  double best_density = mean_shift_from<D>(votes, n, x, h, max_iterations);
  if (best_density > 0.0) best = x;
  const int extra = std::min(seeds, n);
  for (int s = 0; s < extra; ++s) {
    const auto i = static_cast<std::ptrdiff_t>((static_cast<long long>(s) * n) / extra);
    for (int k = 0; k < D; ++k) x[static_cast<std::size_t>(k)] = votes[i * D + k];
    const double d = mean_shift_from<D>(votes, n, x, h, max_iterations);
    if (d > best_density) {
      best_density = d;
      best = x;
    }
  }
  if (density) *density = best_density;
  return best;
}

}  // namespace liex::baseline
