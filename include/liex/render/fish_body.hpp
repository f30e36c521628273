// Zebrafish body surface over the 21-joint midline (joint 0 = snout tip … joint 20 = tail tip).
//
// Each of the 20 bones carries an elliptic tapered capsule whose cross-section has the lateral
// semi-axis w(s) (what the top camera sees as the outline) and the dorsal-ventral semi-axis h(s) (the
// relief in depth) of the radius profile below, s = arc length / body length. A zebrafish is
// laterally compressed (h > w along the trunk); the head is the widest part, the body tapers to a
// thin caudal peduncle and tail. Values for a 30 mm fish (adult Danio rerio: body depth ≈ 18 % and
// head width ≈ 13 % of the length), scaled by (length/30 mm)^radius_exponent for other lengths.
//
//   s          0.00  0.05  0.12  0.22  0.38  0.55  0.70  0.85  1.00
//   w (mm)     0.50  1.30  1.90  1.95  1.70  1.30  0.85  0.50  0.30
//   h (mm)     0.50  1.25  1.75  2.30  2.75  2.40  1.50  1.00  0.70
//
// The dorsal axis of each bone is `up` (default: toward a top camera, −z) made orthogonal to the
// bone — a fish swims back up — or, with dorsal_from_frames, joint j's frame z axis (toward the
// camera in the home pose). The roll of fitted poses is not meaningful (a yaw chain's roll about
// the spine is nearly a gauge freedom for the fitter), hence the default. Every joint is the centre
// of a capsule end, hence inside the body.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "liex/lie/se3.hpp"
#include "liex/render/body_geometry.hpp"

namespace liex::render {

struct FishBodyParams {
  float nominal_length = 30.0f;  ///< head-to-tail length (mm) the profile is given for
  float radius_exponent = 1.0f;  ///< radii scale with (length/nominal)^exponent (isometric fish)
  Eigen::Vector3f up{0.0f, 0.0f, -1.0f};  ///< the dorsal direction (camera coordinates)
  bool dorsal_from_frames = false;        ///< use the joint frames' z axes instead of `up`
  std::vector<ProfileKnot> profile{{0.00f, 0.50f, 0.50f}, {0.05f, 1.30f, 1.25f}, {0.12f, 1.90f, 1.75f},
                                   {0.22f, 1.95f, 2.30f}, {0.38f, 1.70f, 2.75f}, {0.55f, 1.30f, 2.40f},
                                   {0.70f, 0.85f, 1.50f}, {0.85f, 0.50f, 1.00f}, {1.00f, 0.30f, 0.70f}};
};

class FishBody {
 public:
  static constexpr int kJoints = 21;
  static constexpr const char* name() { return "fish"; }

  FishBody() = default;
  explicit FishBody(FishBodyParams p) : p_(std::move(p)) {}
  const FishBodyParams& params() const { return p_; }

  /// Appends the body's primitives for joint frames camera_T_joint (21 of them) to `scene`.
  template <class S>
  void build(std::span<const SE3<S>> frames, Scene& scene) const {
    using V3 = Eigen::Vector3f;
    body_detail::require_joints(frames, kJoints, "FishBody");
    std::array<V3, kJoints> p;
    std::array<float, kJoints> s{};
    for (int j = 0; j < kJoints; ++j) p[j] = body_detail::position(frames[j]);
    float total = 0.0f;
    for (int j = 1; j < kJoints; ++j) {
      total += (p[j] - p[j - 1]).norm();
      s[j] = total;
    }
    if (!(total > 0.0f)) return;
    const float k = std::pow(total / p_.nominal_length, p_.radius_exponent);
    for (float& x : s) x /= total;
    const std::span<const ProfileKnot> prof(p_.profile);
    for (int j = 0; j + 1 < kJoints; ++j) {
      const V3 along = (p[j + 1] - p[j]).normalized();
      const V3 hint = p_.dorsal_from_frames ? body_detail::axis(frames[j], 2) : p_.up;
      const V3 dorsal = body_detail::orthogonal_to(hint, along);
      const float w0 = k * body_detail::profile(prof, s[j], false), w1 = k * body_detail::profile(prof, s[j + 1], false);
      const float h0 = k * body_detail::profile(prof, s[j], true), h1 = k * body_detail::profile(prof, s[j + 1], true);
      const float aspect = 0.5f * (h0 / w0 + h1 / w1);
      body_detail::add_segment(scene, p[j], w0, p[j + 1], w1, dorsal, aspect);
    }
  }

 private:
  FishBodyParams p_;
};

}  // namespace liex::render
