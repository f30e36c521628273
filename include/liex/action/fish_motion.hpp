// Kinematic motion model of a swimming zebrafish, the engine of the synthetic fish action data
// (fish_actions.hpp) and of long synthetic recordings (fish_recording.hpp).
//
// A motion is a sequence of per-frame *controls* (FishControls, flat arrays, one entry per frame):
//   advance   forward displacement of the head along its heading this frame (mm)
//   turn      change of the heading ψ (rotation about the camera axis z, rad) this frame
//   pitch     absolute pitch α of the body (rad; > 0 = head up, toward the camera / the surface)
//   recoil    head yaw oscillation added to the displayed heading (rad; not to the travel direction)
//   bend      the 19 spine yaw angles θ_1 … θ_19 (rad), row-major, 19 per frame
// integrate_fish_motion turns controls + a start state (position, heading) into a PoseTrack of the
// FishSkeleton: base = T(p_k) · R_z(ψ_k + recoil_k) · R_x(−α_k) (the home fish lies along +y from the
// head, so the head looks along −y of its frame; R_x(−α) lifts the head by α), joint yaws = bend.
// Position p integrates `advance` along the head direction R_z(ψ) R_x(−α)·(0, −1, 0); heading changes
// turn the body about the head, or about a point further back (`pivot`, e.g. the centre of mass).
//
// apply_tracking_noise corrupts a track the way a pose estimator / tracker does (paper, "common pose
// estimation errors": orientation flips, displacement along z, sub-optimal shape fits) on top of a
// per-frame Gaussian jitter. Everything is deterministic given the Rng.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "liex/action/pose_track.hpp"
#include "liex/kinematics/forward_kinematics.hpp"
#include "liex/kinematics/pose.hpp"
#include "liex/lie/se3.hpp"
#include "liex/skeletons/fish.hpp"
#include "liex/util/random.hpp"

namespace liex {

inline constexpr int fish_spine_joints = 19;  ///< 1-DoF joints spine_1 … spine_19
inline constexpr double fish_fps = 50.0;      ///< the paper's fish camera (Raytrix R5, 50 FPS)
/// Where a fish turns about (its centre of mass), in body lengths behind the head: about a third.
inline constexpr double fish_turning_pivot = 1.0 / 3.0;

/// Per-frame controls of a fish motion (see the header comment).
struct FishControls {
  std::vector<double> advance, turn, pitch, recoil;
  std::vector<double> bend;  ///< 19 per frame

  int size() const { return static_cast<int>(advance.size()); }
  void resize(int n) {
    const auto m = static_cast<std::size_t>(n);
    advance.assign(m, 0.0);
    turn.assign(m, 0.0);
    pitch.assign(m, 0.0);
    recoil.assign(m, 0.0);
    bend.assign(m * fish_spine_joints, 0.0);
  }
  double& bend_at(int k, int j) { return bend[static_cast<std::size_t>(k * fish_spine_joints + j - 1)]; }
  double bend_at(int k, int j) const { return bend[static_cast<std::size_t>(k * fish_spine_joints + j - 1)]; }
  /// Keeps the first `n` frames (n ≤ size()).
  void truncate(int n) {
    const auto m = static_cast<std::size_t>(n);
    advance.resize(m);
    turn.resize(m);
    pitch.resize(m);
    recoil.resize(m);
    bend.resize(m * fish_spine_joints);
  }
  /// Appends frames [first, first + count) of `o`.
  void append(const FishControls& o, int first, int count) {
    for (int k = first; k < first + count; ++k) {
      const auto i = static_cast<std::size_t>(k);
      advance.push_back(o.advance[i]);
      turn.push_back(o.turn[i]);
      pitch.push_back(o.pitch[i]);
      recoil.push_back(o.recoil[i]);
      for (int j = 1; j <= fish_spine_joints; ++j) bend.push_back(o.bend_at(k, j));
    }
  }
};

/// Where a motion starts: head position (mm, camera frame of the tank), heading ψ (rad) and the
/// pitch the body had there (rad; only used to place the turning centre, see integrate_fish_motion).
struct FishState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double heading = 0.0;
  double pitch = 0.0;
};

/// The point `pivot` body lengths (30 mm × scale) behind the head of a straight fish in state `s`:
/// its turning centre (see integrate_fish_motion).
inline Eigen::Vector3d fish_turning_centre(const FishState& s, double scale, double pivot) {
  return s.position + SO3d::rot_z(s.heading) * (SO3d::rot_x(-s.pitch) * Eigen::Vector3d(0.0, pivot * 30.0 * scale, 0.0));
}

/// Builds the pose track of `controls` from `start` at skeleton scale `scale` (time stamps 0, 1, …
/// in frames). `end` (optional) receives the state after the last frame. `pivot` is where on the
/// body heading changes turn it, in body lengths (30 mm × scale) behind the head: 0 turns the body
/// about the head (its tail swings round); about ⅓ is a fish's centre of mass, about which a real
/// fish turns (the head swings one way, the tail the other). The forward advance moves that point.
inline PoseTrack<FishSkeleton> integrate_fish_motion(const FishControls& controls, const FishState& start, double scale,
                                                     FishState* end = nullptr, double pivot = fish_turning_pivot) {
  const FishSkeleton fish;
  PoseTrack<FishSkeleton> track;
  track.reserve(static_cast<std::size_t>(controls.size()));
  const Eigen::Vector3d behind(0.0, pivot * 30.0 * scale, 0.0);  // head → pivot in the body frame
  double psi = start.heading;
  double alpha = start.pitch;
  Eigen::Vector3d c = pivot != 0.0 ? fish_turning_centre(start, scale, pivot) : start.position;  // the head when pivot = 0
  Eigen::Vector3d p = start.position;
  for (int k = 0; k < controls.size(); ++k) {
    const auto i = static_cast<std::size_t>(k);
    psi += controls.turn[i];
    alpha = controls.pitch[i];
    const SO3d travel = SO3d::rot_z(psi) * SO3d::rot_x(-alpha);
    c += controls.advance[i] * (travel * Eigen::Vector3d(0.0, -1.0, 0.0));
    p = pivot != 0.0 ? Eigen::Vector3d(c - travel * behind) : c;
    const SE3d base(SO3d::rot_z(psi + controls.recoil[i]) * SO3d::rot_x(-alpha), p);
    FishSkeleton::Params q = FishSkeleton::Params::Zero();
    set_base_transform(fish, q, base);
    for (int j = 1; j <= fish_spine_joints; ++j) q(FishSkeleton::dof_start(j)) = controls.bend_at(k, j);
    track.push_back(q, scale, static_cast<double>(k));
  }
  if (end) *end = {p, psi, alpha};
  return track;
}

/// Tracker noise model (defaults: the order of the paper's 0.68 mm average joint error on a 30 mm fish).
struct FishTrackingNoise {
  double position_mm = 0.15;   ///< per-frame jitter of the head position (σ per axis)
  double heading_rad = 0.03;   ///< per-frame jitter of the in-plane orientation (σ, ≈ 1.7°)
  double tilt_rad = 0.02;      ///< per-frame jitter of pitch and roll (σ)
  double bend_rad = 0.03;      ///< per-frame, per-joint jitter of the spine yaws (σ)
  double scale = 0.01;         ///< per-frame relative jitter of the estimated size (σ)
  double glitch_rate = 0.01;   ///< probability per frame that a glitch starts (lasts 1–3 frames)
  double flip_share = 0.4;     ///< glitch kinds: head–tail orientation flip …
  double z_share = 0.3;        ///< … a displacement along the camera axis (1–3 mm) …
                               ///< … otherwise a sub-optimal shape fit (spine yaws off by σ = 0.25 rad)

  static FishTrackingNoise none() {
    FishTrackingNoise n;
    n.position_mm = n.heading_rad = n.tilt_rad = n.bend_rad = n.scale = n.glitch_rate = 0.0;
    return n;
  }
};

/// Adds tracking noise to every frame of `track` in place (see FishTrackingNoise).
inline void apply_tracking_noise(PoseTrack<FishSkeleton>& track, const FishTrackingNoise& noise, Rng& rng) {
  if (noise.position_mm == 0.0 && noise.heading_rad == 0.0 && noise.tilt_rad == 0.0 && noise.bend_rad == 0.0 &&
      noise.scale == 0.0 && noise.glitch_rate == 0.0)
    return;  // no noise: leave the track bit for bit as it is
  const FishSkeleton fish;
  int glitch_left = 0, glitch_kind = 0;
  double glitch_z = 0.0;
  for (int k = 0; k < track.size(); ++k) {
    auto& q = track.params[static_cast<std::size_t>(k)];
    SE3d base = base_transform(fish, q);
    Eigen::Vector3d dp(standard_normal(rng), standard_normal(rng), standard_normal(rng));
    const SO3d jitter = SO3d::rot_z(noise.heading_rad * standard_normal(rng)) *
                        SO3d::rot_x(noise.tilt_rad * standard_normal(rng)) *
                        SO3d::exp(Eigen::Vector3d(0.0, noise.tilt_rad * standard_normal(rng), 0.0));
    base = SE3d(base.so3() * jitter, base.translation() + noise.position_mm * dp);
    for (int j = 1; j <= fish_spine_joints; ++j) q(FishSkeleton::dof_start(j)) += noise.bend_rad * standard_normal(rng);
    auto& s = track.scales[static_cast<std::size_t>(k)];
    s *= std::max(0.5, 1.0 + noise.scale * standard_normal(rng));

    if (glitch_left == 0 && noise.glitch_rate > 0.0 && uniform01(rng) < noise.glitch_rate) {
      glitch_left = 1 + static_cast<int>(uniform_index(rng, 3));
      const double u = uniform01(rng);
      glitch_kind = u < noise.flip_share ? 0 : (u < noise.flip_share + noise.z_share ? 1 : 2);
      glitch_z = (uniform01(rng) < 0.5 ? -1.0 : 1.0) * uniform(rng, 1.0, 3.0);
    }
    if (glitch_left > 0) {
      --glitch_left;
      if (glitch_kind == 0) {
        // Head and tail swapped: the estimate starts at the tail tip and looks the other way, with
        // the bends mirrored along the chain.
        const auto pos = joint_positions(fish.with_scale(s), q);
        const Eigen::Vector3d tail = pos[FishTopology::num_joints - 1];
        const Eigen::Vector3d dir = (pos[FishTopology::num_joints - 2] - tail).normalized();
        const double psi = std::atan2(-dir.x(), dir.y());  // so that R_z(ψ)·(0, 1, 0) = dir (in-plane)
        base = SE3d(SO3d::rot_z(psi), tail);
        FishSkeleton::Params m = q;
        for (int j = 1; j <= fish_spine_joints; ++j)
          m(FishSkeleton::dof_start(j)) = -q(FishSkeleton::dof_start(fish_spine_joints + 1 - j));
        q = m;
      } else if (glitch_kind == 1) {
        base.translation().z() += glitch_z;
      } else {
        for (int j = 1; j <= fish_spine_joints; ++j) q(FishSkeleton::dof_start(j)) += 0.25 * standard_normal(rng);
      }
    }
    set_base_transform(fish, q, base);
  }
}

}  // namespace liex
