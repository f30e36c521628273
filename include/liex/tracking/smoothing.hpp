// Optional offline smoothing of a finished track (not part of Algorithm 3; the paper's tracking
// numbers are without it).
//
// Savitzky–Golay: every joint coordinate is replaced by the value at the frame of the least-squares
// polynomial of degree `order` fitted to the 2h + 1 frames around it (h = half_window). Inside a
// segment the window is truncated at the segment's ends (the fit then becomes one-sided, and its
// degree drops to at most n − 1 for n < order + 1 frames), so the first and last frames are smoothed
// too and no frame borrows from across a re-initialisation. Polynomials of degree ≤ order pass
// through unchanged; white noise of variance σ² leaves with variance σ²·Σₖ cₖ² (cₖ the window's
// coefficients, savitzky_golay_weights).
//
// The track is frame-major: frame f's joints are track[f·joints .. f·joints + joints).
#pragma once

#include <algorithm>
#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace liex::tracking {

struct SavitzkyGolayOptions {
  int half_window = 3;  ///< h: the window is 2h + 1 frames (0: no smoothing)
  int order = 2;        ///< polynomial degree (≥ 0)
};

/// The Savitzky–Golay weights that evaluate, at offset 0, the degree-`order` least-squares
/// polynomial through samples at offsets lo..hi (lo ≤ 0 ≤ hi).
inline std::vector<double> savitzky_golay_weights(int lo, int hi, int order) {
  const int n = hi - lo + 1;
  const int degree = std::min(order, n - 1);
  Eigen::MatrixXd a(n, degree + 1);
  for (int k = 0; k < n; ++k) {
    double x = 1.0;
    for (int p = 0; p <= degree; ++p, x *= static_cast<double>(lo + k)) a(k, p) = x;
  }
  // c = e₀ᵀ (AᵀA)⁻¹ Aᵀ, solved through a QR factorisation for conditioning.
  const Eigen::MatrixXd pinv = a.colPivHouseholderQr().solve(Eigen::MatrixXd::Identity(n, n));
  std::vector<double> c(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) c[static_cast<std::size_t>(k)] = pinv(0, k);
  return c;
}

/// Smooths a frame-major track of `joints` points per frame. `segment_starts` lists the frames
/// where a new segment begins (e.g. the frames whose TrackFrame::initialised is set); frame 0 always
/// does. Throws std::invalid_argument for a track whose size is not a multiple of `joints`, a
/// negative window or order, or a segment start outside the track.
template <class Vector>
std::vector<Vector> savitzky_golay(std::span<const Vector> track, int joints, const SavitzkyGolayOptions& o,
                                   std::span<const long> segment_starts = {}) {
  if (joints < 1 || track.size() % static_cast<std::size_t>(joints) != 0)
    throw std::invalid_argument("savitzky_golay: track of " + std::to_string(track.size()) +
                                " points is not a whole number of frames of " + std::to_string(joints) + " joints");
  if (o.half_window < 0 || o.order < 0)
    throw std::invalid_argument("savitzky_golay: half_window and order must be >= 0");
  const long frames = static_cast<long>(track.size() / static_cast<std::size_t>(joints));
  std::vector<long> bounds{0};
  for (long s : segment_starts) {
    if (s < 0 || s > frames)
      throw std::invalid_argument("savitzky_golay: segment start " + std::to_string(s) + " outside the " +
                                  std::to_string(frames) + "-frame track");
    bounds.push_back(s);
  }
  bounds.push_back(frames);
  std::sort(bounds.begin(), bounds.end());
  bounds.erase(std::unique(bounds.begin(), bounds.end()), bounds.end());

  std::vector<Vector> out(track.begin(), track.end());
  const auto at = [joints](long f, int j) { return static_cast<std::size_t>(f) * static_cast<std::size_t>(joints) + static_cast<std::size_t>(j); };
  for (std::size_t b = 0; b + 1 < bounds.size(); ++b) {
    const long first = bounds[b], last = bounds[b + 1] - 1;
    for (long f = first; f <= last; ++f) {
      const int lo = static_cast<int>(std::max<long>(first - f, -o.half_window));
      const int hi = static_cast<int>(std::min<long>(last - f, o.half_window));
      const std::vector<double> c = savitzky_golay_weights(lo, hi, o.order);
      for (int j = 0; j < joints; ++j) {
        Vector acc = track[at(f, j)] * 0.0;
        for (int k = lo; k <= hi; ++k) acc += c[static_cast<std::size_t>(k - lo)] * track[at(f + k, j)];
        out[at(f, j)] = acc;
      }
    }
  }
  return out;
}

}  // namespace liex::tracking
