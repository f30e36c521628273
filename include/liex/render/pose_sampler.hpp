// Random plausible poses of the three species, placed in the camera's field of view as the Lie-X
// set-ups would see them (top view for fish and mouse, a hand in front of a Kinect).
//
// Common: the global scale s ~ U(scale); the base's in-plane rotation about the optical axis
// ~ U(−π, π), applied after turning the home pose (bones along +y, z toward the camera) to face the
// camera; the joint centroid projects to a pixel uniform in the image less a margin of the body's
// projected half extent, at a depth drawn per species. Angles below in degrees; all uniform unless
// stated. Per species (the ranges are the *Ranges structs' defaults):
//  fish  s ∈ [0.8, 1.1] (24–33 mm; real fish 24.3–32.1 mm); centroid depth ∈ [418, 448] mm (real
//        joints 416–450); base pitch ∈ ±20 (dive/surface), roll ∈ ±10; yaw of spine joints
//        1..19 = bend·w_j + wave + jitter: total bend = ±150·u² (u ~ U(0,1): C-turns rarer than
//        gentle curves), spread with weights w_j ∝ j (the tail bends most); a travelling wave of
//        amplitude ∈ [0, 12]·j/19 per joint, wavelength ∈ [10, 20] joints, random phase; jitter
//        N(0, 2²). The fish is lifted if needed to stay 0.5 mm above the tank bottom.
//  mouse s ∈ [0.8, 1.3] (real spines 41–73 mm vs 54.3 nominal); base pitch ∈ [−10, 20], roll ∈ ±8;
//        spine joints 1..3: yaw ∈ ±35, pitch ∈ ±15, or with probability 0.2 a rearing pose with
//        pitch ∈ [10, 30] each (head up to 90° up); the body is lowered along the floor normal
//        until its lowest surface point is 3 mm above the floor (legs are not modelled); the centroid
//        stays within ±240 mm of the optical axis in x and y (the real arena tracks span ±233 mm).
//  hand  s ∈ [0.9, 1.1]; palm depth ∈ [550, 950] mm (NYU hands); base pitch ∈ ±40 and roll (about
//        the palm's long axis) ∈ ±60: the palm faces the camera, tilted, as in the NYU frames (the
//        200 labelled NYU test frames, fitted rigidly, span pitch 10…40 and roll −15…19; ±60 is three
//        times that, and the back of the hand, |roll| > 90, which NYU does not show, is left out;
//        until session 7 the roll was ±180, palm and back alike); fingers: mcp flexion ∈ [−10, 90],
//        abduction ∈ ±15, pip ∈ [0, 100], dip = (2/3)·pip ± 10; thumb: cmc flexion ∈ [−10, 50],
//        cmc abduction ∈ [−20, 40], mcp ∈ [0, 60], ip ∈ [0, 80].
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "liex/image/camera.hpp"
#include "liex/kinematics/forward_kinematics.hpp"
#include "liex/kinematics/pose.hpp"
#include "liex/lie/se3.hpp"
#include "liex/render/background.hpp"
#include "liex/render/body_model.hpp"
#include "liex/render/scene.hpp"
#include "liex/skeletons/fish.hpp"
#include "liex/skeletons/hand.hpp"
#include "liex/skeletons/mouse.hpp"
#include "liex/util/random.hpp"

namespace liex::render {

struct Range {
  double lo = 0, hi = 0;
  template <class Gen>
  double operator()(Gen& g) const {
    return lo == hi ? lo : uniform<double>(g, lo, hi);
  }
};

struct FishPoseRanges {
  Range scale{0.8, 1.1};
  Range depth{418.0, 448.0};
  double pitch_deg = 20, roll_deg = 10;
  double max_bend_deg = 150, max_wave_deg = 12, jitter_deg = 2;
  Range wavelength{10.0, 20.0};
  double bottom_clearance = 0.5;  ///< mm above the background plane
  double arena_half_width = 0.0;  ///< centroid |x|, |y| ≤ this (mm); 0: anywhere in view
};

struct MousePoseRanges {
  Range scale{0.8, 1.3};
  Range base_pitch_deg{-10.0, 20.0};
  double roll_deg = 8, yaw_deg = 35, pitch_deg = 15;
  double rear_probability = 0.2;
  Range rear_pitch_deg{10.0, 30.0};
  double floor_gap = 3.0;  ///< mm between the body's lowest point and the floor
  double arena_half_width = 240.0;  ///< centroid |x|, |y| ≤ this (mm): the real tracks span ±233 mm
};

struct HandPoseRanges {
  Range scale{0.9, 1.1};
  Range depth{550.0, 950.0};
  double pitch_deg = 40, roll_deg = 60;
  Range mcp_deg{-10.0, 90.0}, pip_deg{0.0, 100.0};
  double abduction_deg = 15, dip_jitter_deg = 10;
  Range thumb_cmc_flex_deg{-10.0, 50.0}, thumb_cmc_abd_deg{-20.0, 40.0}, thumb_mcp_deg{0.0, 60.0},
      thumb_ip_deg{0.0, 80.0};
  double arena_half_width = 0.0;
};

/// One sampled pose: the skeleton's parameters and scale, and the joint frames in camera coordinates.
struct PoseSample {
  Species species = Species::fish;
  double scale = 1.0;
  Eigen::VectorXd params;      ///< pose parameters in the layout of liex::Pose for the species
  std::vector<SE3d> frames;    ///< camera_T_joint
  std::span<const SE3d> frame_span() const { return frames; }
  Eigen::Vector3d position(int j) const { return frames[static_cast<std::size_t>(j)].translation(); }
};

class RandomPoseSource {
 public:
  RandomPoseSource(Species species, const PinholeCamera<double>& camera, Background background = Background::none(),
                   BodyModel body = BodyModel{})
      : species_(species), camera_(camera), background_(std::move(background)), body_(std::move(body)) {
    if (body_joints(body_) != joints(species))  // a default-constructed BodyModel is the fish's
      body_ = default_body(species);
    sample_.species = species;
    scene_.reserve(64);
  }

  FishPoseRanges fish;
  MousePoseRanges mouse;
  HandPoseRanges hand;

  /// Facing the camera (object z → camera −z, object y → image up), then in-plane rotation φ, then
  /// the object-frame tilts (pitch about x, roll about y): the base orientation of every sample.
  static SO3d facing(double phi, double pitch, double roll) {
    return SO3d::rot_z(phi) * SO3d::rot_x(std::numbers::pi) * SO3d::rot_x(pitch) * SO3d::rot_y(roll);
  }
  /// The tilts (pitch, roll) in degrees of a base rotation r = camera_R_base = facing(φ, pitch, roll)
  /// for any φ (pitch ∈ [−90, 90], roll ∈ (−180, 180]): the camera-z row of the rotation is
  /// (cos p·sin r, −sin p, −cos p·cos r), whatever the in-plane turn.
  static Eigen::Vector2d tilt_deg(const Eigen::Matrix3d& r) {
    const double deg = 180.0 / std::numbers::pi;
    return {std::asin(std::clamp(-r(2, 1), -1.0, 1.0)) * deg, std::atan2(r(2, 0), -r(2, 2)) * deg};
  }

  Species species() const { return species_; }
  static int joints(Species s) {
    return s == Species::fish ? FishTopology::num_joints
                              : s == Species::mouse ? MouseTopology::num_joints : HandTopology::num_joints;
  }

  template <class Gen>
  const PoseSample& sample(Gen& gen) {
    switch (species_) {
      case Species::fish: sample_fish(gen); break;
      case Species::mouse: sample_mouse(gen); break;
      case Species::hand: sample_hand(gen); break;
    }
    return sample_;
  }
  const PoseSample& last() const { return sample_; }

 private:
  static double rad(double deg) { return deg * std::numbers::pi / 180.0; }
  template <class Gen>
  static double sym(Gen& g, double deg) {
    return rad(uniform<double>(g, -deg, deg));
  }

  template <class M, class Gen>
  void finish(const M& model, typename M::Params& params, const SO3d& rot, double depth, double floor_gap,
              bool lift_only, double arena, Gen& gen) {
    // Home-placed FK (base at the origin with the sampled orientation).
    set_base_transform(model, params, SE3d(rot, Eigen::Vector3d::Zero()));
    auto frames = make_joint_array<SE3d>(model);
    forward_kinematics(model, params, std::span<SE3d>(frames));
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const SE3d& f : frames) centroid += f.translation();
    centroid /= double(frames.size());
    double extent = 0.0;
    for (const SE3d& f : frames) extent = std::max(extent, (f.translation() - centroid).norm());
    // Target pixel and depth.
    const double m = std::min(0.45 * std::min(camera_.width, camera_.height),
                              std::abs(camera_.fx) * (extent + 10.0) / depth + 2.0);
    double u0 = m, u1 = camera_.width - 1 - m, v0 = m, v1 = camera_.height - 1 - m;
    if (arena > 0.0) {
      const double au = std::abs(camera_.fx) * arena / depth, av = std::abs(camera_.fy) * arena / depth;
      u0 = std::max(u0, camera_.cx - au);
      u1 = std::min(u1, camera_.cx + au);
      v0 = std::max(v0, camera_.cy - av);
      v1 = std::min(v1, camera_.cy + av);
    }
    const double u = u1 > u0 ? uniform<double>(gen, u0, u1) : 0.5 * (u0 + u1);
    const double v = v1 > v0 ? uniform<double>(gen, v0, v1) : 0.5 * (v0 + v1);
    Eigen::Vector3d shift = camera_.unproject(u, v, depth) - centroid;
    // Floor contact / clearance along the background plane's normal.
    if (background_.has_plane() && floor_gap >= 0.0) {
      for (SE3d& f : frames) f.translation() += shift;
      scene_.clear();
      build_body(body_, std::span<const SE3d>(frames), scene_);
      const Eigen::Vector3f n = background_.normal().cast<float>();  // n·x = offset on the plane
      float lowest = -Primitive::kMiss;
      for (const Primitive& p : scene_.primitives()) lowest = std::max(lowest, p.support(n));
      const double move = (background_.offset() - floor_gap) - double(lowest);  // along n
      if (!lift_only || move < 0.0) shift += move * background_.normal();
    }
    set_base_transform(model, params, SE3d(rot, shift));
    sample_.frames.resize(frames.size());
    forward_kinematics(model, params, std::span<SE3d>(sample_.frames));
    sample_.params = params;
    sample_.scale = model.scale();
  }

  template <class Gen>
  void sample_fish(Gen& gen) {
    const FishPoseRanges& r = fish;
    const FishSkeleton model(r.scale(gen));
    FishSkeleton::Params params = FishSkeleton::Params::Zero();
    const double u = uniform01(gen);
    const double bend = (uniform01(gen) < 0.5 ? -1.0 : 1.0) * rad(r.max_bend_deg) * u * u;
    const double amp = rad(uniform<double>(gen, 0.0, r.max_wave_deg));
    const double lambda = r.wavelength(gen), phase = uniform<double>(gen, 0.0, 2.0 * std::numbers::pi);
    constexpr int n = FishTopology::num_joints - 2;  // joints 1..19 bend
    const double wsum = double(n) * (n + 1) / 2.0;
    for (int j = 1; j <= n; ++j) {
      const double a = bend * double(j) / wsum + amp * double(j) / n * std::sin(2.0 * std::numbers::pi * j / lambda + phase) +
                       rad(r.jitter_deg) * standard_normal<double>(gen);
      params(model.dof_start(j)) = a;  // yaw (∂3)
    }
    const SO3d rot = facing(uniform<double>(gen, -std::numbers::pi, std::numbers::pi), sym(gen, r.pitch_deg),
                            sym(gen, r.roll_deg));
    finish(model, params, rot, r.depth(gen), r.bottom_clearance, true, r.arena_half_width, gen);
  }

  template <class Gen>
  void sample_mouse(Gen& gen) {
    const MousePoseRanges& r = mouse;
    const MouseSkeleton model(r.scale(gen));
    MouseSkeleton::Params params = MouseSkeleton::Params::Zero();
    const bool rear = uniform01(gen) < r.rear_probability;
    for (int j = 1; j <= 3; ++j) {
      const int k = model.dof_start(j);  // yaw_pitch stores (rx = pitch, rz = yaw)
      params(k) = rear ? rad(r.rear_pitch_deg(gen)) : sym(gen, r.pitch_deg);
      params(k + 1) = sym(gen, r.yaw_deg);
    }
    const SO3d rot = facing(uniform<double>(gen, -std::numbers::pi, std::numbers::pi), rad(r.base_pitch_deg(gen)),
                            sym(gen, r.roll_deg));
    // Provisional depth 25 mm above the floor at the image centre; the floor contact fixes it.
    const double floor_depth = background_.has_plane() ? background_.depth_at(camera_, camera_.cx, camera_.cy) : 880.0;
    finish(model, params, rot, floor_depth - 25.0, r.floor_gap, false, r.arena_half_width, gen);
  }

  template <class Gen>
  void sample_hand(Gen& gen) {
    const HandPoseRanges& r = hand;
    const HandSkeleton model(r.scale(gen));
    HandSkeleton::Params params = HandSkeleton::Params::Zero();
    // Thumb (3 cmc: yaw_pitch, 4 mcp, 5 ip: pitch).
    params(model.dof_start(3)) = rad(r.thumb_cmc_flex_deg(gen));
    params(model.dof_start(3) + 1) = rad(r.thumb_cmc_abd_deg(gen));
    params(model.dof_start(4)) = rad(r.thumb_mcp_deg(gen));
    params(model.dof_start(5)) = rad(r.thumb_ip_deg(gen));
    for (int root : {7, 11, 15, 19}) {
      params(model.dof_start(root)) = rad(r.mcp_deg(gen));
      params(model.dof_start(root) + 1) = sym(gen, r.abduction_deg);
      const double pip = rad(r.pip_deg(gen));
      params(model.dof_start(root + 1)) = pip;
      params(model.dof_start(root + 2)) = std::max(0.0, 2.0 / 3.0 * pip + sym(gen, r.dip_jitter_deg));
    }
    const SO3d rot = facing(uniform<double>(gen, -std::numbers::pi, std::numbers::pi), sym(gen, r.pitch_deg),
                            sym(gen, r.roll_deg));
    finish(model, params, rot, r.depth(gen), -1.0, true, r.arena_half_width, gen);
  }

  Species species_;
  PinholeCamera<double> camera_;
  Background background_;
  BodyModel body_;
  Scene scene_;
  PoseSample sample_;
};

}  // namespace liex::render
