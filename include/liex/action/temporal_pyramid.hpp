// Temporal pyramid pooling (the paper's {4, 2, 1} pyramid over a 32-frame sequence).
//
// Level L splits the T frames into L contiguous segments [round(i·T/L), round((i+1)·T/L)); the
// levels are taken in the order given ({4, 2, 1}: 4 + 2 + 1 = 7 segments). Each segment contributes
// the per-dimension mean and population standard deviation (divide by n) of the frame features
// inside it. Layout of the output: segment after segment (finest level first, earliest segment
// first), and within a segment [mean (D values), std (D values)]; so the descriptor has
// 2 · D · Σ levels entries (D = per-frame dimensions; 14·D for {4, 2, 1}).
#pragma once

#include <cmath>
#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace liex {

struct PyramidSegment {
  int begin = 0;  ///< first frame
  int end = 0;    ///< one past the last frame
};

/// Total number of segments of the pyramid `levels`.
inline int pyramid_segment_count(std::span<const int> levels) {
  int n = 0;
  for (int l : levels) n += l;
  return n;
}

/// Output size of temporal_pyramid for `frame_dims` features per frame.
inline int pyramid_dims(int frame_dims, std::span<const int> levels) {
  return 2 * frame_dims * pyramid_segment_count(levels);
}

/// The segments of the pyramid over `frames` frames; throws std::invalid_argument when a level is
/// < 1 or larger than `frames` (a segment would be empty).
inline std::vector<PyramidSegment> pyramid_segments(int frames, std::span<const int> levels) {
  if (levels.empty()) throw std::invalid_argument("temporal pyramid: no levels");
  std::vector<PyramidSegment> segs;
  for (int l : levels) {
    if (l < 1 || l > frames)
      throw std::invalid_argument("temporal pyramid: level " + std::to_string(l) + " does not split " +
                                  std::to_string(frames) + " frames into non-empty segments");
    for (int i = 0; i < l; ++i) {
      const auto b = static_cast<int>(std::lround(static_cast<double>(i) * frames / l));
      const auto e = static_cast<int>(std::lround(static_cast<double>(i + 1) * frames / l));
      segs.push_back({b, e});
    }
  }
  return segs;
}

/// Mean and std of the columns of `per_frame` (D × T, one column per frame) over every segment,
/// written to `out` (size 2·D·segments.size(), see the layout above). No allocation.
template <class Derived, class OutDerived>
void temporal_pyramid(const Eigen::MatrixBase<Derived>& per_frame, std::span<const PyramidSegment> segments,
                      Eigen::MatrixBase<OutDerived>& out) {
  const Eigen::Index d = per_frame.rows();
  if (out.size() != 2 * d * static_cast<Eigen::Index>(segments.size()))
    throw std::invalid_argument("temporal_pyramid: output has " + std::to_string(out.size()) + " entries, expected " +
                                std::to_string(2 * d * static_cast<Eigen::Index>(segments.size())));
  using OutScalar = typename OutDerived::Scalar;
  Eigen::Index o = 0;
  for (const PyramidSegment& sg : segments) {
    if (sg.begin < 0 || sg.end > per_frame.cols() || sg.end <= sg.begin)
      throw std::invalid_argument("temporal_pyramid: segment [" + std::to_string(sg.begin) + ", " +
                                  std::to_string(sg.end) + ") outside the " + std::to_string(per_frame.cols()) +
                                  " frames");
    const double n = sg.end - sg.begin;
    for (Eigen::Index r = 0; r < d; ++r) {
      double sum = 0.0;
      for (int c = sg.begin; c < sg.end; ++c) sum += static_cast<double>(per_frame(r, c));
      const double mean = sum / n;
      double sq = 0.0;  // two-pass: no cancellation for large offsets (positions in mm)
      for (int c = sg.begin; c < sg.end; ++c) {
        const double dv = static_cast<double>(per_frame(r, c)) - mean;
        sq += dv * dv;
      }
      out(o + r) = static_cast<OutScalar>(mean);
      out(o + d + r) = static_cast<OutScalar>(std::sqrt(sq / n));
    }
    o += 2 * d;
  }
}

}  // namespace liex
