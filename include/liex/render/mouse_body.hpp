// Lab-mouse body surface over the 5-joint spine.
//
// Head end: joint 4 (the snout); joint 0 is the base at the tail root. Evidence in the real Lie-X
// spine tracks (bii/mouse S1–S3): joint 4 is the one that rises when the mouse rears (its depth
// reaches 786–802 mm, 1st percentile, while joint 0 stays at ≥ 838 mm), and the last bone (3 → 4,
// neck to snout, ≈ 16 mm) is the longest, as a mouse head is.
//
// Body: elliptic tapered capsules along the four bones with the per-joint semi-axes below (lateral w,
// dorsal-ventral h; mm at the skeleton's nominal 54.3 mm spine), an ellipsoidal head between joints 3 and 4 and
// two ears. The top camera sees the back: the dorsal axis is `up` (default −z, toward a top camera)
// made orthogonal to each bone, or the joint frames' z axes with dorsal_from_frames (fitted poses
// have an arbitrary roll about the spine, so the default does not rely on it). The real annotations are depth readings of the back
// surface, so the spine sits `spine_depth` below the back: each cross-section's centre is shifted
// ventrally by max(0, h − spine_depth), which keeps every joint inside the body.
//
//   joint              0 tail root  1 hips  2 mid-back  3 shoulders  4 snout
//   w (mm)             9.0          12.5    13.0        10.5         2.5
//   h (mm)             8.0          10.0    10.5         9.0         2.5
//   head ellipsoid: centre 35 % of the way from joint 3 to 4, semi-axes 8 (lateral) × 9 (along) × 7.5
//   ears: 15 % of the way, ±6.5 mm lateral, +4.5 mm dorsal, semi-axes 3.5 × 1.5 × 3.5
// Radii scale with (spine length / 54.3 mm)^radius_exponent; the exponent is ½ because the real
// per-frame spine lengths (41–73 mm) vary mostly by stretching and crouching, not by body size.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <span>

#include "liex/lie/se3.hpp"
#include "liex/render/body_geometry.hpp"
#include "liex/skeletons/mouse.hpp"

namespace liex::render {

/// Sum of the mouse skeleton's bone lengths at scale 1 (mm).
inline float nominal_spine_length() {
  double l = 0.0;
  for (const auto& o : MouseTopology::offsets) l += std::sqrt(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]);
  return static_cast<float>(l);
}

struct MouseBodyParams {
  float nominal_length = nominal_spine_length();  ///< spine length at scale 1 (the skeleton's, 54.3 mm)
  float radius_exponent = 0.5f;
  std::array<float, 5> half_width{9.0f, 12.5f, 13.0f, 10.5f, 2.5f};
  std::array<float, 5> half_height{8.0f, 10.0f, 10.5f, 9.0f, 2.5f};
  float spine_depth = 4.0f;      ///< mm below the back surface at which the spine joints lie
  Eigen::Vector3f up{0.0f, 0.0f, -1.0f};  ///< the dorsal direction (camera coordinates): the back faces up
  bool dorsal_from_frames = false;        ///< use the joint frames' z axes instead of `up`
  float head_position = 0.35f;   ///< head ellipsoid centre, fraction of the 3 → 4 bone
  Eigen::Vector3f head_semi_axes{8.0f, 9.0f, 7.5f};  ///< lateral, along, dorsal
  bool ears = true;
  float ear_position = 0.15f;
  Eigen::Vector3f ear_offset{6.5f, 0.0f, 4.5f};      ///< lateral (±), along, dorsal
  Eigen::Vector3f ear_semi_axes{3.5f, 1.5f, 3.5f};
  /// Beyond the paper's body, off by default: a tail leaving the tail root's cross-section centre
  /// backwards (away from joint 1, level) and down to the floor at camera depth `tail_floor_mm`,
  /// reached `tail_drop_mm` behind the root, then lying on it for `tail_lie_mm` more; round, radius
  /// tail_radius[0] at the root, [1] where it meets the floor, [2] at its end (mm at the nominal
  /// spine, scaled like the body). The tail marks the body's back end for a top camera.
  bool tail = false;
  float tail_floor_mm = 880.0f;
  float tail_drop_mm = 25.0f;
  float tail_lie_mm = 40.0f;
  std::array<float, 3> tail_radius{2.2f, 1.6f, 1.0f};
};

class MouseBody {
 public:
  static constexpr int kJoints = 5;
  static constexpr int kHead = 4;
  static constexpr const char* name() { return "mouse"; }

  MouseBody() = default;
  explicit MouseBody(const MouseBodyParams& p) : p_(p) {}
  const MouseBodyParams& params() const { return p_; }

  template <class S>
  void build(std::span<const SE3<S>> frames, Scene& scene) const {
    using V3 = Eigen::Vector3f;
    using M3 = Eigen::Matrix3f;
    body_detail::require_joints(frames, kJoints, "MouseBody");
    std::array<V3, kJoints> p;
    for (int j = 0; j < kJoints; ++j) p[j] = body_detail::position(frames[j]);
    float total = 0.0f;
    for (int j = 1; j < kJoints; ++j) total += (p[j] - p[j - 1]).norm();
    if (!(total > 0.0f)) return;
    const float k = std::pow(total / p_.nominal_length, p_.radius_exponent);

    // Per-joint dorsal axis: `up` (or the frame's z), orthogonal to the bone leaving the joint (the
    // last joint uses the bone arriving at it).
    std::array<V3, kJoints> along, dorsal, centre;
    for (int j = 0; j < kJoints; ++j) {
      const int a = j + 1 < kJoints ? j : j - 1;
      along[j] = (p[a + 1] - p[a]).normalized();
      const V3 hint = p_.dorsal_from_frames ? body_detail::axis(frames[j], 2) : p_.up;
      dorsal[j] = body_detail::orthogonal_to(hint, along[j]);
      const float shift = std::max(0.0f, k * (p_.half_height[j] - p_.spine_depth));
      centre[j] = p[j] - shift * dorsal[j];
    }
    for (int j = 0; j + 1 < kJoints; ++j) {
      const float w0 = k * p_.half_width[j], w1 = k * p_.half_width[j + 1];
      const float aspect = 0.5f * (p_.half_height[j] / p_.half_width[j] + p_.half_height[j + 1] / p_.half_width[j + 1]);
      const V3 ax = (centre[j + 1] - centre[j]).normalized();
      body_detail::add_segment(scene, centre[j], w0, centre[j + 1], w1, body_detail::orthogonal_to(dorsal[j], ax),
                               aspect);
    }
    if (p_.tail) {
      V3 back = p[0] - p[1];
      back.z() = 0.0f;  // level: along the floor (camera z is depth)
      if (back.squaredNorm() > 0.0f) {
        back.normalize();
        const float r0 = k * p_.tail_radius[0], r1 = k * p_.tail_radius[1], r2 = k * p_.tail_radius[2];
        V3 touch = centre[0] + p_.tail_drop_mm * back;
        touch.z() = std::max(centre[0].z(), p_.tail_floor_mm - r1);
        V3 end = touch + p_.tail_lie_mm * back;
        end.z() = std::max(centre[0].z(), p_.tail_floor_mm - r2);
        scene.add(Primitive::round_cone(centre[0], r0, touch, r1));
        scene.add(Primitive::round_cone(touch, r1, end, r2));
      }
    }
    // Head and ears, in the frame (lateral, along, dorsal) of the 3 → 4 bone.
    const V3 fwd = (p[4] - p[3]).normalized();
    const V3 up = body_detail::orthogonal_to(dorsal[3], fwd);
    const V3 lat = fwd.cross(up);
    M3 rot;
    rot << lat, fwd, up;
    const V3 spine_head = centre[3] + p_.head_position * (centre[4] - centre[3]);
    scene.add(Primitive::ellipsoid(spine_head, rot, k * p_.head_semi_axes));
    if (p_.ears) {
      const V3 base = centre[3] + p_.ear_position * (centre[4] - centre[3]) + k * p_.ear_offset.z() * up +
                      k * p_.ear_offset.y() * fwd;
      for (float side : {-1.0f, 1.0f})
        scene.add(Primitive::ellipsoid(base + side * k * p_.ear_offset.x() * lat, rot, k * p_.ear_semi_axes));
    }
  }

 private:
  MouseBodyParams p_;
};

}  // namespace liex::render
