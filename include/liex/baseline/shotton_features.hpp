// The depth-invariant two-point offset feature of Shotton et al. (PAMI 2013), used by the paper's RF
// baseline, and a FeatureSpace over sampled object pixels.
//
// For a pixel x of depth d(x) and offsets u, v (pixel·mm),
//     f(x; u, v) = d(x + u/d(x)) − d(x + v/d(x)),
// reads off the object or outside the image returning kBackgroundDepth. Dividing the offsets by
// d(x) makes the probes cover the same metric extent on the object at any distance from the camera.
//
// liex addition (documented in docs/rf-baseline.md): a sample may carry an in-plane angle β by which
// the offsets are turned before they are applied (the RF baseline's F2 turns its features by the
// orientation F1 estimated, so that F2 sees every object in a canonical heading). The turn is a
// rotation about the optical axis of the camera-frame direction of the offset, i.e. in pixels
//     du' = c·du − s·(fx/fy)·dv,   dv' = s·(fy/fx)·du + c·dv,     c = cos β, s = sin β,
// which also holds for cameras with fy < 0 (NYU). β = 0 gives the plain Shotton feature.
#pragma once

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "liex/estimation/pose_features.hpp"
#include "liex/io/binary.hpp"
#include "liex/util/random.hpp"

namespace liex::baseline {

/// The two offsets of one feature, pixel·mm (u = (u[0], u[1]) in (column, row) pixels × mm).
struct ShottonFeature {
  float u[2] = {0, 0};
  float v[2] = {0, 0};
};

inline void write_feature(ByteWriter& w, const ShottonFeature& f) {
  for (float x : f.u) w.put<float>(x);
  for (float x : f.v) w.put<float>(x);
}
inline ShottonFeature read_feature(ByteReader& r, std::type_identity<ShottonFeature>) {
  ShottonFeature f;
  for (float& x : f.u) x = r.get<float>("feature offset u");
  for (float& x : f.v) x = r.get<float>("feature offset v");
  if (!(std::isfinite(f.u[0]) && std::isfinite(f.u[1]) && std::isfinite(f.v[0]) && std::isfinite(f.v[1])))
    r.fail("feature offset is not finite");
  return f;
}

/// One pixel at which features are evaluated: its centre (crop pixels), 1/d(x) and the turn
/// (cos β, sin β and the camera's fx/fy, see the file comment).
struct ShottonPixel {
  float u = 0, v = 0;      ///< pixel centre (column + 0.5, row + 0.5)
  float inv_depth = 0;     ///< 1 / d(x), 1/mm
  float c = 1, s = 0;      ///< cos β, sin β
  float ratio = 1;         ///< fx / fy of the view's camera
};

/// d at the (rounded-down) pixel position, or kBackgroundDepth off the image or the object.
inline float shotton_read(const DepthImage& image, float pu, float pv) {
  if (!(pu >= 0.0f && pv >= 0.0f && pu < static_cast<float>(image.width()) && pv < static_cast<float>(image.height())))
    return kBackgroundDepth;
  const float d = image(static_cast<int>(pu), static_cast<int>(pv));
  return DepthImage::valid(d) ? d : kBackgroundDepth;
}

/// f(x; u, v) at one pixel of an object-only depth image.
inline float evaluate_shotton(const DepthImage& image, const ShottonPixel& x, const ShottonFeature& f) {
  const float ir = 1.0f / x.ratio;
  const float du = (x.c * f.u[0] - x.s * x.ratio * f.u[1]) * x.inv_depth;
  const float dv = (x.s * ir * f.u[0] + x.c * f.u[1]) * x.inv_depth;
  const float eu = (x.c * f.v[0] - x.s * x.ratio * f.v[1]) * x.inv_depth;
  const float ev = (x.s * ir * f.v[0] + x.c * f.v[1]) * x.inv_depth;
  return shotton_read(image, x.u + du, x.v + dv) - shotton_read(image, x.u + eu, x.v + ev);
}

/// Evaluator for one query pixel (prediction time).
struct ShottonEvaluator {
  const DepthImage* image;
  ShottonPixel pixel;
  float operator()(const ShottonFeature& f) const { return evaluate_shotton(*image, pixel, f); }
};

/// How candidate offsets are drawn: both components uniform in [−half, half] (pixel·mm); with
/// probability `second_at_pixel` the second offset is zero, v = 0 (depth relative to the pixel).
struct ShottonSampling {
  float half_pxmm = 30000.0f;
  float second_at_pixel = 0.5f;
};

inline ShottonFeature sample_shotton_feature(const ShottonSampling& s, Rng& rng) {
  ShottonFeature f;
  for (float& x : f.u) x = uniform<float>(rng, -s.half_pxmm, s.half_pxmm);
  const bool at_pixel = uniform01(rng) < s.second_at_pixel;
  for (float& x : f.v) x = at_pixel ? 0.0f : uniform<float>(rng, -s.half_pxmm, s.half_pxmm);
  return f;
}

/// The ShottonPixel of crop pixel (col, row) with depth d, turned by (c, s).
inline ShottonPixel make_shotton_pixel(const DepthView& view, int col, int row, float d, float c = 1.0f,
                                       float s = 0.0f) {
  return {static_cast<float>(col) + 0.5f, static_cast<float>(row) + 0.5f, 1.0f / d, c, s,
          view.camera.fx / view.camera.fy};
}

/// Training samples: pixels of several object views. The views' images must outlive the space.
class ShottonPixelSpace {
 public:
  using Feature = ShottonFeature;

  explicit ShottonPixelSpace(ShottonSampling sampling) : sampling_(sampling) {
    if (!(sampling.half_pxmm > 0.0f) || !std::isfinite(sampling.half_pxmm))
      throw std::invalid_argument("ShottonPixelSpace: the offset range must be positive and finite");
  }

  void reserve(std::size_t n) {
    pixels_.reserve(n);
    view_of_.reserve(n);
  }
  /// Adds a pixel of `view` (which must stay alive); returns its sample index.
  int add(const DepthView* view, const ShottonPixel& p) {
    if (!view || !view->depth) throw std::invalid_argument("ShottonPixelSpace: null view");
    views_.push_back(view->depth);
    view_of_.push_back(static_cast<std::int32_t>(views_.size() - 1));
    pixels_.push_back(p);
    return num_samples() - 1;
  }
  /// Adds a pixel of the view added last (cheaper than add for many pixels of one view).
  int add_same_view(const ShottonPixel& p) {
    if (views_.empty()) throw std::logic_error("ShottonPixelSpace::add_same_view before add");
    view_of_.push_back(static_cast<std::int32_t>(views_.size() - 1));
    pixels_.push_back(p);
    return num_samples() - 1;
  }

  int num_samples() const { return static_cast<int>(pixels_.size()); }
  Feature sample_feature(Rng& rng) const { return sample_shotton_feature(sampling_, rng); }
  float evaluate(const Feature& f, int sample) const {
    const auto i = static_cast<std::size_t>(sample);
    return evaluate_shotton(*views_[static_cast<std::size_t>(view_of_[i])], pixels_[i], f);
  }
  const ShottonPixel& pixel(int sample) const { return pixels_[static_cast<std::size_t>(sample)]; }
  const ShottonSampling& sampling() const { return sampling_; }

 private:
  ShottonSampling sampling_;
  std::vector<const DepthImage*> views_;
  std::vector<std::int32_t> view_of_;
  std::vector<ShottonPixel> pixels_;
};

/// One object pixel: crop column, row and depth (mm).
struct ObjectPixel {
  int col = 0, row = 0;
  float depth = 0;
};
/// The object pixels (valid depths) of a view in raster order, written to `out` (cleared first; its
/// capacity is reused, so steady-state calls do not allocate).
inline void object_pixels(const DepthImage& image, std::vector<ObjectPixel>& out) {
  out.clear();
  for (int r = 0; r < image.height(); ++r)
    for (int c = 0; c < image.width(); ++c) {
      const float d = image(c, r);
      if (DepthImage::valid(d)) out.push_back({c, r, d});
    }
}

}  // namespace liex::baseline
