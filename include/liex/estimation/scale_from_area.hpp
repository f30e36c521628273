// A per-frame estimate of the object's scale from its area (beyond the paper).
//
// The paper draws every initial pose's scale from U[0.9, 1.1] around the model's scale (SPEC §3),
// and the cascade never changes a candidate's scale, so an animal smaller or larger than the
// skeleton's scale 1 is fitted with the wrong bone lengths by every candidate. The object's area
// measures its size: a pixel at depth z covers z² / (fx·|fy|) mm² of a plane facing the camera, so
//   A = Σ over object pixels z² / (fx·|fy|)     (mm², object_area_mm2)
// grows with the square of the object's scale for a given pose. With the calibration
//   k = median over the training views of √A / truth scale     (calibrate_area_scale)
// the frame's scale estimate is ŝ = √A / k, and the initial scales are drawn from
// ŝ·U[scale_min, scale_max] instead of model scale·U[scale_min, scale_max] (InitialPoseOptions::area_scale).
// An object cut off by the frame's border (DepthView::clipped) keeps the model's scale.
// It holds for bodies whose silhouette seen from the camera changes little with their pose (the fish);
// a rearing mouse or a flexing hand changes its area, so it is an option per species.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "liex/estimation/pose_features.hpp"

namespace liex {

/// The object's area seen by the view's camera (mm²): Σ z² / (fx·|fy|) over the valid pixels
/// (depth > 0 and finite). 0 for a view without valid pixels; NaN when the intrinsics are not finite.
inline double object_area_mm2(const DepthView& view) {
  const DepthImage& d = *view.depth;
  const float* p = d.data();
  const std::size_t n = static_cast<std::size_t>(d.width()) * static_cast<std::size_t>(d.height());
  double sum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double z = p[i];
    if (z > 0 && z < std::numeric_limits<double>::infinity()) sum += z * z;
  }
  return sum / (static_cast<double>(view.camera.fx) * std::abs(static_cast<double>(view.camera.fy)));
}

/// The calibration k of the area scale: the median over the views of √A / scale (mm per unit
/// scale). Clipped views (DepthView::clipped) and views whose ratio is not finite and positive are
/// left out; throws std::invalid_argument when none is left (names `what`).
inline double calibrate_area_scale(std::span<const DepthView> views, std::span<const double> scales,
                                   const std::string& what = "area scale calibration") {
  if (views.size() != scales.size()) throw std::invalid_argument(what + ": " + std::to_string(views.size()) +
                                                                 " views but " + std::to_string(scales.size()) + " scales");
  std::vector<double> ratios;
  ratios.reserve(views.size());
  for (std::size_t i = 0; i < views.size(); ++i) {
    if (views[i].clipped) continue;
    const double r = std::sqrt(object_area_mm2(views[i])) / scales[i];
    if (std::isfinite(r) && r > 0) ratios.push_back(r);
  }
  if (ratios.empty()) throw std::invalid_argument(what + ": no view with a finite, positive area and scale");
  const std::size_t mid = ratios.size() / 2;
  std::nth_element(ratios.begin(), ratios.begin() + static_cast<std::ptrdiff_t>(mid), ratios.end());
  double median = ratios[mid];
  if (ratios.size() % 2 == 0) median = 0.5 * (median + *std::max_element(ratios.begin(), ratios.begin() + static_cast<std::ptrdiff_t>(mid)));
  return median;
}

/// The scale the initial poses of `view` are drawn around: `model_scale`, or with k > 0 the area
/// estimate √A / k — which falls back to `model_scale` for a clipped view (an object cut off by the
/// frame's border shows only part of its area) and when it is not finite and positive (a view
/// without valid pixels cannot reach here: the foreground extraction rejects it).
inline double area_scale_estimate(const DepthView& view, double k, double model_scale) {
  if (!(k > 0) || view.clipped) return model_scale;
  const double s = std::sqrt(object_area_mm2(view)) / k;
  return std::isfinite(s) && s > 0 ? s : model_scale;
}

}  // namespace liex
