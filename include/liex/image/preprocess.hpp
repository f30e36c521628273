// Foreground extraction, the preprocessing step of Lie-X (SPEC §3): one object per image or patch. The
// object's pixels are found by
//   1. validity and an absolute depth range [near, far], dropping background markers (≥ background_at_or_above),
//      optionally only inside a region of interest;
//   2. optionally removing a background plane (given, or fitted robustly to the image border strip):
//      pixels not at least plane_margin in front of it are background;
//   3. optionally a depth band [d_ref, d_ref + band] from the nearest remaining depth d_ref
//      (the object is the thing closest to the camera);
//   4. optionally keeping only the largest connected component (4- or 8-connected).
// The result holds the mask, bounding box, the object's 3D point cloud (camera.unproject), the 2D
// centre of the object pixels, their mean depth and from these the base joint's start location:
// base_start = camera.unproject(centre_uv, mean_depth).
//
// No object (an empty image, no valid pixel, everything removed as background, or fewer than min_pixels
// left) is an error: extract_foreground throws liex::NoForegroundError (a std::runtime_error) whose
// message says which step removed everything. A failed plane fit throws std::runtime_error.
//
// Per-frame use: keep one Foreground and pass it to every call; its buffers (mask, cloud, workspace)
// are reused, so steady-state calls on same-sized frames do not allocate.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "liex/image/camera.hpp"
#include "liex/image/connected_components.hpp"
#include "liex/image/depth_image.hpp"
#include "liex/image/pixel_box.hpp"
#include "liex/image/plane_fit.hpp"

namespace liex {

/// Thrown when a frame holds no foreground object.
class NoForegroundError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class BackgroundPlane {
  none,        ///< no plane removal
  given,       ///< use ForegroundOptions::plane
  fit_border,  ///< RANSAC-fit a plane to the valid pixels of the image border strip
};

struct ForegroundOptions {
  // Step 1.
  float near = 0.0f;                                          ///< mm; pixels nearer are background
  float far = std::numeric_limits<float>::infinity();         ///< mm; pixels farther are background
  float background_at_or_above = std::numeric_limits<float>::infinity();  ///< e.g. 2000 for NYU (≈ 2001)
  std::optional<PixelBox> roi;                                ///< only pixels inside (clipped to the image)
  // Step 2.
  BackgroundPlane plane_mode = BackgroundPlane::none;
  Plane plane;                 ///< for BackgroundPlane::given
  float plane_margin = 10.0f;  ///< mm in front of the plane still counted as background
  int border_width = 8;        ///< pixels; the strip sampled by fit_border
  PlaneFitOptions plane_fit;   ///< RANSAC settings for fit_border
  // Step 3.
  float band_from_nearest = 0.0f;  ///< mm; > 0 keeps [d_ref, d_ref + band]
  int nearest_outliers = 0;        ///< d_ref skips this many nearest pixels (flying pixels, noise)
  // Step 4.
  bool largest_component = true;
  Connectivity connectivity = Connectivity::eight;
  int min_pixels = 1;  ///< fewer object pixels → NoForegroundError
  bool compute_cloud = true;  ///< fill Foreground::cloud (the statistics are computed either way)
};

/// Result of extract_foreground (reuse one across frames).
struct Foreground {
  int width = 0, height = 0;
  std::vector<std::uint8_t> mask;     ///< row-major, 1 = object
  PixelBox box;                       ///< tight bounding box of the object pixels
  int pixel_count = 0;
  std::vector<Eigen::Vector3d> cloud;  ///< camera-frame points of the object pixels (mm), raster order
  Eigen::Vector2d centre_uv = Eigen::Vector2d::Zero();       ///< mean (u, v) of the object pixels
  double mean_depth = 0.0;                                   ///< mean depth of the object pixels (mm)
  Eigen::Vector3d base_start = Eigen::Vector3d::Zero();      ///< unproject(centre_uv, mean_depth)
  Eigen::Vector3d cloud_centroid = Eigen::Vector3d::Zero();  ///< 3D mean of the cloud
  float depth_min = 0.0f, depth_max = 0.0f;                  ///< depth range of the object pixels
  std::optional<PlaneFit> plane;  ///< the background plane used (fitted or given), if any

  bool in_object(int u, int v) const {
    return u >= 0 && v >= 0 && u < width && v < height && mask[std::size_t(v) * std::size_t(width) + std::size_t(u)];
  }

  /// Scratch buffers, reused across calls.
  struct Workspace {
    ComponentWorkspace components;
    std::vector<Eigen::Vector3d> border_points;
    std::vector<Eigen::Vector3d> plane_inliers;
    std::vector<float> depths;
  } work;
};

namespace preprocess_detail {
inline std::string mm(double x) {
  std::string s = std::to_string(x);
  s.erase(s.find_last_not_of('0') + 1);
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}
[[noreturn]] inline void no_object(const std::string& why) {
  throw NoForegroundError("extract_foreground: no foreground object: " + why);
}
}  // namespace preprocess_detail

/// Extracts the foreground object of `depth` into `out` (see the header comment for the steps).
/// Throws NoForegroundError when there is none, std::invalid_argument for inconsistent options.
template <class S>
void extract_foreground(const DepthImage& depth, const PinholeCamera<S>& camera, const ForegroundOptions& o,
                        Foreground& out) {
  using preprocess_detail::mm;
  using preprocess_detail::no_object;
  if (!(o.near <= o.far)) throw std::invalid_argument("extract_foreground: near > far");
  if (o.band_from_nearest < 0.0f || o.nearest_outliers < 0 || o.border_width < 1 || o.min_pixels < 1)
    throw std::invalid_argument("extract_foreground: negative band/outliers or border_width/min_pixels < 1");
  const int w = depth.width(), h = depth.height();
  out.width = w;
  out.height = h;
  out.mask.resize(depth.size());
  out.cloud.clear();
  out.pixel_count = 0;
  out.plane.reset();
  if (depth.empty()) no_object("the image is empty (" + std::to_string(w) + "x" + std::to_string(h) + ")");

  const auto unproject = [&](int u, int v, float d) -> Eigen::Vector3d {
    return camera.unproject(S(u), S(v), S(d)).template cast<double>();
  };
  const auto index = [w](int u, int v) { return std::size_t(v) * std::size_t(w) + std::size_t(u); };

  // Step 1: valid pixels, depth range, background markers, region of interest.
  const PixelBox roi = o.roi ? o.roi->clipped(w, h) : PixelBox{0, 0, w, h};
  if (roi != PixelBox{0, 0, w, h}) std::fill(out.mask.begin(), out.mask.end(), std::uint8_t{0});
  std::size_t n_valid = 0, n_candidates = 0;
  // The bounding box of the candidates: every later step looks only inside it (the object is
  // usually a small part of the frame).
  PixelBox box_in{w, h, 0, 0};
  const float bg = std::min(o.background_at_or_above, std::numeric_limits<float>::infinity());
  const float near = o.near, far = o.far;
  for (int v = roi.v0; v < roi.v1; ++v) {
    const float* row = depth.data() + index(0, v);
    std::uint8_t* mrow = out.mask.data() + index(0, v);
    int row_valid = 0, row_candidates = 0;
    int u = roi.u0;
#if defined(__SSE2__)
    // Four pixels at a time; the same tests as the scalar loop below (comparisons with NaN fail).
    {
      const __m128 zero = _mm_setzero_ps(), inf = _mm_set1_ps(std::numeric_limits<float>::infinity());
      const __m128 lim = _mm_set1_ps(bg), lo = _mm_set1_ps(near), hi = _mm_set1_ps(far);
      for (; u + 4 <= roi.u1; u += 4) {
        const __m128 d = _mm_loadu_ps(row + u);
        const __m128 valid = _mm_and_ps(_mm_and_ps(_mm_cmpgt_ps(d, zero), _mm_cmplt_ps(d, inf)), _mm_cmplt_ps(d, lim));
        const __m128 in_range = _mm_and_ps(valid, _mm_and_ps(_mm_cmpge_ps(d, lo), _mm_cmple_ps(d, hi)));
        const auto valid_bits = static_cast<unsigned>(_mm_movemask_ps(valid));
        const auto in_bits = static_cast<unsigned>(_mm_movemask_ps(in_range));
        // (A table, not std::popcount: without -mpopcnt that is a library call.)
        constexpr int bits_set[16] = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};
        row_valid += bits_set[valid_bits];
        row_candidates += bits_set[in_bits];
        // Bit k of in_bits → byte k (little-endian) of the four mask bytes.
        const std::uint32_t bytes = (in_bits & 1u) | ((in_bits & 2u) << 7) | ((in_bits & 4u) << 14) | ((in_bits & 8u) << 21);
        std::memcpy(mrow + u, &bytes, 4);
      }
    }
#endif
    // Branch-free (whether a noisy pixel is in range is unpredictable): the tests are combined as
    // integers. DepthImage::valid(d): > 0 and finite (d < bg ≤ ∞; NaN fails every test).
    for (; u < roi.u1; ++u) {
      const float d = row[u];
      const int valid = static_cast<int>(d > 0.0f) & static_cast<int>(d < std::numeric_limits<float>::infinity()) &
                        static_cast<int>(d < bg);
      const int in_range = valid & static_cast<int>(d >= near) & static_cast<int>(d <= far);
      row_valid += valid;
      row_candidates += in_range;
      mrow[u] = static_cast<std::uint8_t>(in_range);
    }
    n_valid += std::size_t(row_valid);
    n_candidates += std::size_t(row_candidates);
    if (row_candidates > 0) {
      int first = roi.u0, last = roi.u1 - 1;
      while (!mrow[first]) ++first;
      while (!mrow[last]) --last;
      box_in = {std::min(box_in.u0, first), std::min(box_in.v0, v), std::max(box_in.u1, last + 1), v + 1};
    }
  }
  const auto region = [&o] { return std::string(o.roi ? " in the region of interest" : ""); };
  if (n_valid == 0)
    no_object("no valid depth" + region() + " (all pixels 0, NaN, infinite or at/beyond the background " +
              mm(o.background_at_or_above) + " mm)");
  if (n_candidates == 0)
    no_object(std::to_string(n_valid) + " valid pixels" + region() + ", none in the depth range [" + mm(o.near) +
              ", " + mm(o.far) + "] mm");

  // Step 2: background plane.
  if (o.plane_mode != BackgroundPlane::none) {
    if (o.plane_mode == BackgroundPlane::given) {
      out.plane = PlaneFit{o.plane, 0, 0.0};
    } else {
      auto& pts = out.work.border_points;
      pts.clear();
      const int b = o.border_width;
      for (int v = 0; v < h; ++v)
        for (int u = 0; u < w; ++u) {
          if (u >= b && u < w - b && v >= b && v < h - b) {
            u = w - b - 1;  // skip the interior of this row
            continue;
          }
          const float d = depth(u, v);
          if (DepthImage::valid(d) && d < o.background_at_or_above) pts.push_back(unproject(u, v, d));
        }
      try {
        out.plane = fit_plane_ransac(pts, o.plane_fit, out.work.plane_inliers);
      } catch (const std::runtime_error& e) {
        throw std::runtime_error(std::string("extract_foreground: background plane fit on the ") +
                                 std::to_string(b) + "-pixel border failed: " + e.what());
      }
    }
    const Plane& pl = out.plane->plane;
    n_candidates = 0;
    for (int v = box_in.v0; v < box_in.v1; ++v)
      for (int u = box_in.u0; u < box_in.u1; ++u) {
        auto& m = out.mask[index(u, v)];
        if (!m) continue;
        if (pl.signed_distance(unproject(u, v, depth(u, v))) <= double(o.plane_margin))
          m = 0;
        else
          ++n_candidates;
      }
    if (n_candidates == 0)
      no_object("every candidate pixel lies within " + mm(o.plane_margin) + " mm of the background plane or behind it");
  }

  // Step 3: depth band from the nearest remaining depth.
  if (o.band_from_nearest > 0.0f) {
    auto& ds = out.work.depths;
    ds.clear();
    for (int v = box_in.v0; v < box_in.v1; ++v)
      for (int u = box_in.u0; u < box_in.u1; ++u)
        if (out.mask[index(u, v)]) ds.push_back(depth(u, v));
    const std::size_t k = std::min(std::size_t(o.nearest_outliers), ds.size() - 1);
    std::nth_element(ds.begin(), ds.begin() + std::ptrdiff_t(k), ds.end());
    const float limit = ds[k] + o.band_from_nearest;
    const float lower = ds[k];
    for (int v = box_in.v0; v < box_in.v1; ++v)
      for (int u = box_in.u0; u < box_in.u1; ++u) {
        auto& m = out.mask[index(u, v)];
        if (m && (depth(u, v) > limit || depth(u, v) < lower)) m = 0;
      }
  }

  // Step 4: largest connected component; the later loops need to look only inside it.
  PixelBox object_in = box_in;
  if (o.largest_component) keep_largest_component(out.mask, w, h, o.connectivity, out.work.components, box_in, &object_in);

  // Statistics of the object pixels.
  double su = 0.0, sv = 0.0, sd = 0.0;
  Eigen::Vector3d sp = Eigen::Vector3d::Zero();
  int count = 0;
  PixelBox box{w, h, 0, 0};
  float dmin = std::numeric_limits<float>::infinity(), dmax = 0.0f;
  for (int v = object_in.v0; v < object_in.v1; ++v)
    for (int u = object_in.u0; u < object_in.u1; ++u) {
      if (!out.mask[index(u, v)]) continue;
      const float d = depth(u, v);
      ++count;
      su += u;
      sv += v;
      sd += d;
      const Eigen::Vector3d p = unproject(u, v, d);
      sp += p;
      if (o.compute_cloud) out.cloud.push_back(p);
      box = {std::min(box.u0, u), std::min(box.v0, v), std::max(box.u1, u + 1), std::max(box.v1, v + 1)};
      dmin = std::min(dmin, d);
      dmax = std::max(dmax, d);
    }
  if (count < o.min_pixels)
    no_object("the object has " + std::to_string(count) + " pixels, fewer than min_pixels = " +
              std::to_string(o.min_pixels));
  out.pixel_count = count;
  out.box = box;
  out.centre_uv = Eigen::Vector2d(su / count, sv / count);
  out.mean_depth = sd / count;
  out.base_start =
      camera.unproject(S(out.centre_uv.x()), S(out.centre_uv.y()), S(out.mean_depth)).template cast<double>();
  out.cloud_centroid = sp / count;
  out.depth_min = dmin;
  out.depth_max = dmax;
}

/// Convenience form returning a fresh Foreground.
template <class S>
Foreground extract_foreground(const DepthImage& depth, const PinholeCamera<S>& camera,
                              const ForegroundOptions& o = {}) {
  Foreground f;
  extract_foreground(depth, camera, o, f);
  return f;
}

/// A metric crop: the pixels and depth range of a cube of side `cube_mm` centred on the point seen at
/// pixel (u, v) with depth d (NYU / DeepPrior-style hand crops, e.g. cube_mm = 250). The box holds the
/// pixel centres within ±(cube_mm / 2)·|f| / d of (u, v); it is not clipped to the image (use
/// PixelBox::clipped). near/far = d ∓ cube_mm / 2.
struct CubeCrop {
  PixelBox box;
  float near = 0.0f, far = 0.0f;
};

template <class S>
CubeCrop cube_crop(const PinholeCamera<S>& camera, double u, double v, double d, double cube_mm = 250.0) {
  if (!(d > 0.0) || !std::isfinite(d) || !(cube_mm > 0.0) || !std::isfinite(u) || !std::isfinite(v))
    throw std::invalid_argument("cube_crop: need finite u, v and depth > 0, cube > 0 (got u " + std::to_string(u) +
                                ", v " + std::to_string(v) + ", d " + std::to_string(d) + ", cube " +
                                std::to_string(cube_mm) + ")");
  const double half = 0.5 * cube_mm;
  const double ru = half * std::abs(double(camera.fx)) / d, rv = half * std::abs(double(camera.fy)) / d;
  CubeCrop c;
  c.box = {static_cast<int>(std::ceil(u - ru)), static_cast<int>(std::ceil(v - rv)),
           static_cast<int>(std::floor(u + ru)) + 1, static_cast<int>(std::floor(v + rv)) + 1};
  c.near = static_cast<float>(d - half);
  c.far = static_cast<float>(d + half);
  return c;
}

}  // namespace liex
