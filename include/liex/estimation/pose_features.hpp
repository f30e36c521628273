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
};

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
  // DepthImage::valid(d): > 0 and finite.
  const int use = inside & static_cast<int>(d > 0.0f) & static_cast<int>(d < std::numeric_limits<float>::infinity());
  const std::uint32_t mask = 0u - static_cast<std::uint32_t>(use);
  return std::bit_cast<float>((std::bit_cast<std::uint32_t>(d) & mask) |
                              (std::bit_cast<std::uint32_t>(kBackgroundDepth) & ~mask));
}

/// φ of one feature for one anchor.
inline float evaluate_pose_feature(const DepthView& view, const FeatureAnchor& a, const PoseIndexedFeature& f) {
  const Eigen::Vector3f u(f.u[0], f.u[1], f.u[2]), v(f.v[0], f.v[1], f.v[2]);
  const Eigen::Vector3f pu = a.position + a.scale * (a.rotation * u);
  if (f.kind == PoseFeatureKind::surface) return depth_at(*view.depth, view.camera, pu) - pu.z();
  const Eigen::Vector3f pv = a.position + a.scale * (a.rotation * v);
  return depth_at(*view.depth, view.camera, pu) - depth_at(*view.depth, view.camera, pv);
}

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
