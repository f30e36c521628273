// Pose-indexed depth-difference features (SPEC §4, paper section "Random Forests, Pose-indexed Depth
// features, and Binary Tests").
//
// For an anchor joint at camera-frame position x with current frame rotation R (from the partial
// pose g_{Θ̃1:j}) and skeleton scale s, a feature holds two offsets u, v drawn in the home pose's
// object frame (mm at scale 1); it reads
//     φ = d_I(Proj(x + s·R·u)) − d_I(Proj(x + s·R·v)),
// i.e. the offsets move and turn with the current pose, which makes the feature invariant to the
// object's position, in-plane orientation and size. Reads outside the image or off the object give a
// large background constant. The object-only depth image comes from preprocessing (non-object
// pixels invalid).
//
// Beyond the paper, a second kind of test compares the image with the pose's own depth:
//     φ_surface = d_I(Proj(p)) − p_z,   p = x + s·R·u,
// the depth of the observed surface behind the offset point relative to the point itself. The
// paper's difference of two reads does not change when the pose moves along the line of sight, so
// neither a regressor nor the learned metric can see a candidate's depth error with it; this kind
// can. OffsetSampling::surface_fraction sets the share of such tests among the candidates drawn
// (0, the default, gives the paper's features only).
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "liex/image/camera.hpp"
#include "liex/image/depth_image.hpp"
#include "liex/io/binary.hpp"
#include "liex/util/random.hpp"

namespace liex {

/// Depth returned for reads outside the image or the object (mm).
inline constexpr float kBackgroundDepth = 10000.0f;

enum class PoseFeatureKind : std::int32_t {
  difference = 0,  ///< d_I(Proj(x + sRu)) − d_I(Proj(x + sRv)) (the paper's)
  surface = 1,     ///< d_I(Proj(x + sRu)) − (x + sRu)_z (v unused)
};

struct PoseIndexedFeature {
  std::int32_t anchor = 0;  ///< which of the sample's anchors (0 for the per-joint regressors)
  PoseFeatureKind kind = PoseFeatureKind::difference;
  float u[3] = {0, 0, 0};
  float v[3] = {0, 0, 0};
};

inline void write_feature(ByteWriter& w, const PoseIndexedFeature& f) {
  w.put<std::int32_t>(f.anchor);
  w.put<std::int32_t>(static_cast<std::int32_t>(f.kind));
  for (float x : f.u) w.put<float>(x);
  for (float x : f.v) w.put<float>(x);
}
inline PoseIndexedFeature read_feature(ByteReader& r, std::type_identity<PoseIndexedFeature>) {
  PoseIndexedFeature f;
  f.anchor = r.get<std::int32_t>("feature anchor");
  const auto kind = r.get<std::int32_t>("feature kind");
  if (kind != 0 && kind != 1) r.fail("unknown pose-feature kind " + std::to_string(kind));
  f.kind = static_cast<PoseFeatureKind>(kind);
  for (float& x : f.u) x = r.get<float>("feature offset");
  for (float& x : f.v) x = r.get<float>("feature offset");
  return f;
}

/// The frame a feature's offsets are expressed in: a joint's position and rotation in camera
/// coordinates, and the skeleton's scale.
struct FeatureAnchor {
  Eigen::Matrix3f rotation = Eigen::Matrix3f::Identity();
  Eigen::Vector3f position = Eigen::Vector3f::Zero();
  float scale = 1.0f;
};

/// How candidate offsets are drawn: uniformly in a box of the home frame (mm at scale 1) centred
/// on the anchor; with probability `second_at_anchor` the second offset is the anchor itself
/// (v = 0), which gives depth-relative-to-joint tests.
struct OffsetSampling {
  float half_x = 50.0f, half_y = 50.0f, half_z = 0.0f;
  float second_at_anchor = 0.5f;
  float surface_fraction = 0.0f;  ///< probability that a candidate test is PoseFeatureKind::surface
  int anchors = 1;  ///< anchors per sample features may refer to
};

/// An object-only depth image (possibly a crop) with the camera that sees it (for a crop, the
/// principal point is shifted by the crop's origin).
struct DepthView {
  const DepthImage* depth = nullptr;
  PinholeCamera<float> camera;
  /// The object touches the border of its frame (or of the foreground's region of interest), so
  /// part of it may be cut off: its area is then no measure of its size (set by make_object_view).
  bool clipped = false;
};

namespace pose_features_detail {
/// `d` where the read counts (`inside` is 1 and d is valid: > 0 and finite), else the background
/// constant, selected by a bit mask.
inline float read_or_background(int inside, float d) {
  const int use = inside & static_cast<int>(d > 0.0f) & static_cast<int>(d < std::numeric_limits<float>::infinity());
  const std::uint32_t mask = 0u - static_cast<std::uint32_t>(use);
  return std::bit_cast<float>((std::bit_cast<std::uint32_t>(d) & mask) |
                              (std::bit_cast<std::uint32_t>(kBackgroundDepth) & ~mask));
}
}  // namespace pose_features_detail

/// d_I at the projection of a camera-frame point, or the background constant. Branch-free apart
/// from the empty-image check: whether a read lands on the object is data-dependent and
/// unpredictable, and this runs at every node of every tree walk. (The tests are combined as
/// integers and the result selected by a bit mask: the compiler turns combined bools back into
/// branches.) The values are exactly those of the plain form: a point at z ≤ 1e-3, outside the
/// image or on an invalid pixel reads the background.
inline float depth_at(const DepthImage& image, const PinholeCamera<float>& cam, const Eigen::Vector3f& p) {
  if (image.empty()) return kBackgroundDepth;
  const float z = p.z();
  const float inv = 1.0f / std::max(z, 1e-3f);  // z itself wherever the read can count
  const float uf = cam.fx * p.x() * inv + cam.cx, vf = cam.fy * p.y() * inv + cam.cy;
  const float w = static_cast<float>(image.width()), h = static_cast<float>(image.height());
  const int inside = static_cast<int>(z > 1e-3f) & static_cast<int>(uf >= 0.0f) & static_cast<int>(vf >= 0.0f) &
                     static_cast<int>(uf < w) & static_cast<int>(vf < h);
  // Clamped into the image (NaN → 0) so that the conversion and the read are always defined.
  const int u = static_cast<int>(std::min(w - 1.0f, std::max(0.0f, uf)));
  const int v = static_cast<int>(std::min(h - 1.0f, std::max(0.0f, vf)));
  const float d = image.data()[static_cast<std::size_t>(v) * static_cast<std::size_t>(image.width()) + static_cast<std::size_t>(u)];
  return pose_features_detail::read_or_background(inside, d);
}

/// φ of one feature for one anchor, the plain form: the reference that the SSE2 form of
/// evaluate_pose_feature reproduces bit for bit, and its stand-in where SSE2 is not available.
inline float evaluate_pose_feature_scalar(const DepthView& view, const FeatureAnchor& a, const PoseIndexedFeature& f) {
  const Eigen::Vector3f u(f.u[0], f.u[1], f.u[2]), v(f.v[0], f.v[1], f.v[2]);
  const Eigen::Vector3f pu = a.position + a.scale * (a.rotation * u);
  if (f.kind == PoseFeatureKind::surface) return depth_at(*view.depth, view.camera, pu) - pu.z();
  const Eigen::Vector3f pv = a.position + a.scale * (a.rotation * v);
  return depth_at(*view.depth, view.camera, pu) - depth_at(*view.depth, view.camera, pv);
}

#if defined(__SSE2__)
namespace pose_features_detail {
/// position + scale·(R·o) in lanes 0–2 (lane 3 is not used) from the scaled columns s·R_k, with the
/// float operations of the Eigen expression in its order: Eigen folds the scalar into the matrix,
/// (s·R_ik)·o_k, and sums a row of a 3 × 3 product as t0 + (t1 + t2).
inline __m128 offset_point(__m128 sc0, __m128 sc1, __m128 sc2, __m128 position, const float* o) {
  return _mm_add_ps(position, _mm_add_ps(_mm_mul_ps(sc0, _mm_set1_ps(o[0])),
                                         _mm_add_ps(_mm_mul_ps(sc1, _mm_set1_ps(o[1])), _mm_mul_ps(sc2, _mm_set1_ps(o[2])))));
}
}  // namespace pose_features_detail

/// φ of one feature for one anchor. Both offset points and both projections are computed four
/// lanes at a time (the node test of every tree walk; it was most of a tracking step), with the
/// same float operations in the same order as evaluate_pose_feature_scalar, so the values are
/// identical (a test checks it) — including NaN poses and reads off the image or the object.
inline float evaluate_pose_feature(const DepthView& view, const FeatureAnchor& a, const PoseIndexedFeature& f) {
  using pose_features_detail::offset_point;
  const DepthImage& image = *view.depth;
  if (image.empty()) return evaluate_pose_feature_scalar(view, a, f);
  // Columns of the column-major rotation; each load stays inside the matrix (the third is loaded
  // from element 5 and turned so that lanes 0–2 hold column 2).
  const float* r = a.rotation.data();
  const __m128 scale = _mm_set1_ps(a.scale);
  const __m128 r5 = _mm_loadu_ps(r + 5);
  const __m128 sc0 = _mm_mul_ps(scale, _mm_loadu_ps(r)), sc1 = _mm_mul_ps(scale, _mm_loadu_ps(r + 3));
  const __m128 sc2 = _mm_mul_ps(scale, _mm_shuffle_ps(r5, r5, _MM_SHUFFLE(0, 3, 2, 1)));
  const __m128 position = _mm_setr_ps(a.position.x(), a.position.y(), a.position.z(), 0.0f);
  const __m128 pu = offset_point(sc0, sc1, sc2, position, f.u);
  const __m128 pv = offset_point(sc0, sc1, sc2, position, f.v);
  // Lanes (x_u, y_u, x_v, y_v) and their depths (z_u, z_u, z_v, z_v).
  const __m128 xy = _mm_movelh_ps(pu, pv);
  const __m128 z = _mm_shuffle_ps(pu, pv, _MM_SHUFFLE(2, 2, 2, 2));
  const __m128 z_min = _mm_set1_ps(1e-3f);
  // 1 / std::max(z, 1e-3f): max(z_min, z) keeps a NaN z as std::max does.
  const __m128 inv = _mm_div_ps(_mm_set1_ps(1.0f), _mm_max_ps(z_min, z));
  const auto& cam = view.camera;
  const __m128 uv = _mm_add_ps(_mm_mul_ps(_mm_mul_ps(_mm_setr_ps(cam.fx, cam.fy, cam.fx, cam.fy), xy), inv),
                               _mm_setr_ps(cam.cx, cam.cy, cam.cx, cam.cy));
  const float w = static_cast<float>(image.width()), h = static_cast<float>(image.height());
  const __m128 size = _mm_setr_ps(w, h, w, h), zero = _mm_setzero_ps();
  // z > 1e-3, 0 ≤ u < w and 0 ≤ v < h per read (a NaN fails every test).
  const int in = _mm_movemask_ps(
      _mm_and_ps(_mm_cmpgt_ps(z, z_min), _mm_and_ps(_mm_cmpge_ps(uv, zero), _mm_cmplt_ps(uv, size))));
  // Clamped into the image as depth_at does: max(uv, 0) sends NaN to 0 like std::max(0, uv).
  const __m128i px = _mm_cvttps_epi32(_mm_min_ps(_mm_max_ps(uv, zero), _mm_sub_ps(size, _mm_set1_ps(1.0f))));
  alignas(16) std::int32_t q[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(q), px);
  const auto stride = static_cast<std::size_t>(image.width());
  const float* data = image.data();
  const float du = pose_features_detail::read_or_background(static_cast<int>((in & 3) == 3),
      data[static_cast<std::size_t>(q[1]) * stride + static_cast<std::size_t>(q[0])]);
  if (f.kind == PoseFeatureKind::surface) return du - _mm_cvtss_f32(z);
  const float dv = pose_features_detail::read_or_background(static_cast<int>((in & 12) == 12),
      data[static_cast<std::size_t>(q[3]) * stride + static_cast<std::size_t>(q[2])]);
  return du - dv;
}
#else
inline float evaluate_pose_feature(const DepthView& view, const FeatureAnchor& a, const PoseIndexedFeature& f) {
  return evaluate_pose_feature_scalar(view, a, f);
}
#endif

/// Draws one candidate feature.
inline PoseIndexedFeature sample_pose_feature(const OffsetSampling& s, Rng& rng) {
  PoseIndexedFeature f;
  f.anchor = s.anchors > 1 ? static_cast<std::int32_t>(uniform_index(rng, static_cast<std::uint64_t>(s.anchors))) : 0;
  const float half[3] = {s.half_x, s.half_y, s.half_z};
  for (int k = 0; k < 3; ++k) f.u[k] = uniform<float>(rng, -half[k], half[k]);
  if (s.surface_fraction > 0.0f && uniform01(rng) < s.surface_fraction) {
    f.kind = PoseFeatureKind::surface;
    return f;
  }
  const bool at_anchor = uniform01(rng) < s.second_at_anchor;
  for (int k = 0; k < 3; ++k) f.v[k] = at_anchor ? 0.0f : uniform<float>(rng, -half[k], half[k]);
  return f;
}

/// Training set view for the forests: sample i is (view, `anchors` anchors). The views' images must
/// outlive the feature space; anchors are owned and are updated between cascade stages.
class PoseIndexedFeatureSpace {
 public:
  using Feature = PoseIndexedFeature;

  explicit PoseIndexedFeatureSpace(OffsetSampling sampling) : sampling_(sampling) {
    if (sampling.anchors < 1) throw std::invalid_argument("PoseIndexedFeatureSpace: need at least one anchor per sample");
  }

  void clear() {
    views_.clear();
    anchors_.clear();
  }
  void reserve(std::size_t samples) {
    views_.reserve(samples);
    anchors_.reserve(samples * static_cast<std::size_t>(sampling_.anchors));
  }
  /// Adds a sample with default anchors; returns its index.
  int add(const DepthView* view) {
    views_.push_back(view);
    anchors_.resize(anchors_.size() + static_cast<std::size_t>(sampling_.anchors));
    return num_samples() - 1;
  }
  FeatureAnchor& anchor(int sample, int a) {
    return anchors_[static_cast<std::size_t>(sample) * static_cast<std::size_t>(sampling_.anchors) + static_cast<std::size_t>(a)];
  }
  FeatureAnchor* anchors(int sample) { return &anchor(sample, 0); }

  int num_samples() const { return static_cast<int>(views_.size()); }
  Feature sample_feature(Rng& rng) const { return sample_pose_feature(sampling_, rng); }
  float evaluate(const Feature& f, int sample) const {
    const auto base = static_cast<std::size_t>(sample) * static_cast<std::size_t>(sampling_.anchors);
    return evaluate_pose_feature(*views_[static_cast<std::size_t>(sample)], anchors_[base + static_cast<std::size_t>(f.anchor)], f);
  }
  const OffsetSampling& sampling() const { return sampling_; }

 private:
  OffsetSampling sampling_;
  std::vector<const DepthView*> views_;
  std::vector<FeatureAnchor> anchors_;
};

/// Evaluator for one query (a view and its anchors) at prediction time.
struct PoseFeatureEvaluator {
  const DepthView* view;
  const FeatureAnchor* anchors;
  float operator()(const PoseIndexedFeature& f) const { return evaluate_pose_feature(*view, anchors[f.anchor], f); }
};

}  // namespace liex
