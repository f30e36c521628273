// The tank the synthetic fish swim in: what the top-view camera sees and where the water is.
//
// A real action data set only holds what the camera recorded: a fish that swims out of the field
// of view, below the tank bottom or above the water surface is not in it. The generator of the
// action sequences (fish_actions.hpp) therefore keeps every joint of every frame inside a
// box (FishTank, camera frame of the tank: z toward the camera, the fish at z < 0):
//
//   x, y ∈ [−half_width, half_width]             the field of view, 140 × 140 mm: the real BII fish
//                                                 tracks reach 70–77 mm from the image centre; the
//                                                 rendered image (render::setups::fish()) covers
//                                                 ±75.9 mm at 400 mm, ±87 mm at the bottom
//   z ∈ [bottom_z + margin, surface_z − margin]   the water column (bottom 460 mm below the camera,
//                                                 as render::setups::fish(); surface at 400 mm),
//                                                 margin = the body's half-thickness and then some
//
// Tools (all deterministic):
//   tank_overflow(track, tank)         how far (mm) and in how many frames a track leaves the box
//   fit_pitch_to_tank(c, ...)          scales a motion's pitch down (bisection) until its vertical
//                                      travel fits the water column from a given start depth
//                                      (a dive in a shallow tank descends less steeply; a motion
//                                      that already fits is left bit for bit as it is)
//   place_in_tank(c, scale, tank, rng) a start state uniformly among those that keep the whole
//                                      motion in the box: heading drawn uniformly until the
//                                      motion's footprint fits (at most `placement_tries`), then
//                                      the position uniform over the feasible range; when no
//                                      heading fits (a long fast scoot is longer than the view)
//                                      the tried heading with the least overflow, centred
//
// The long recordings (fish_recording.hpp) cannot choose a start for each action (the fish goes on
// from where it is); they plan their segments to stay in the same box instead.
//
// Whole tracks move rigidly with their start state (integrate_fish_motion from (p, ψ) is the track
// from the origin moved by R_z(ψ), p), so the footprint is computed once per motion.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <vector>

#include <Eigen/Core>

#include "liex/action/fish_motion.hpp"
#include "liex/kinematics/forward_kinematics.hpp"
#include "liex/util/random.hpp"

namespace liex {

struct FishTank {
  double half_width = 70.0;   ///< the field of view: x, y ∈ [−70, 70] mm
  double surface_z = -400.0;  ///< the water surface, 400 mm below the camera
  double bottom_z = -460.0;   ///< the tank bottom (render::setups::fish_tank_bottom_mm)
  double margin = 3.0;        ///< joints keep this far from the surface and the bottom (mm)
  int placement_tries = 64;   ///< headings tried by place_in_tank

  double z_low() const { return bottom_z + margin; }
  double z_high() const { return surface_z - margin; }
};

/// How a track relates to the tank: the largest distance (mm) of a joint outside the box and the
/// frames with at least one joint outside.
struct TankOverflow {
  double max_mm = 0.0;
  int frames_outside = 0;
};

namespace fish_tank_detail {

/// Joint positions of every frame (frames × 21, row-major).
inline std::vector<Eigen::Vector3d> track_joints(const PoseTrack<FishSkeleton>& track) {
  const FishSkeleton fish;
  std::vector<Eigen::Vector3d> out;
  out.reserve(static_cast<std::size_t>(track.size()) * FishTopology::num_joints);
  for (int k = 0; k < track.size(); ++k) {
    const auto i = static_cast<std::size_t>(k);
    for (const auto& p : joint_positions(fish.with_scale(track.scales[i]), track.params[i])) out.push_back(p);
  }
  return out;
}

inline double outside(double v, double lo, double hi) { return std::max({0.0, lo - v, v - hi}); }

/// The lowest and highest z of `joints`.
inline void z_range(const std::vector<Eigen::Vector3d>& joints, double& lo, double& hi) {
  lo = std::numeric_limits<double>::infinity();
  hi = -lo;
  for (const auto& p : joints) {
    lo = std::min(lo, p.z());
    hi = std::max(hi, p.z());
  }
}

/// The joints of a motion integrated from the origin with heading 0 (turning about `pivot`).
inline std::vector<Eigen::Vector3d> motion_joints(const FishControls& c, double scale, double pivot) {
  return track_joints(integrate_fish_motion(c, FishState{}, scale, nullptr, pivot));
}

}  // namespace fish_tank_detail

inline TankOverflow tank_overflow(const PoseTrack<FishSkeleton>& track, const FishTank& tank = {}) {
  using fish_tank_detail::outside;
  const auto joints = fish_tank_detail::track_joints(track);
  TankOverflow r;
  constexpr std::size_t J = FishTopology::num_joints;
  for (std::size_t k = 0; k * J < joints.size(); ++k) {
    double frame = 0.0;
    for (std::size_t j = 0; j < J; ++j) {
      const Eigen::Vector3d& p = joints[k * J + j];
      frame = std::max({frame, outside(p.x(), -tank.half_width, tank.half_width),
                        outside(p.y(), -tank.half_width, tank.half_width), outside(p.z(), tank.z_low(), tank.z_high())});
    }
    r.max_mm = std::max(r.max_mm, frame);
    r.frames_outside += frame > 0.0 ? 1 : 0;
  }
  return r;
}

/// Scales `c.pitch` by the largest factor in [0, 1] (bisection, 1/2^24 resolution) for which the
/// motion started at depth `start_z` stays in the water column; returns the factor (1 = untouched).
/// With `start_z` = NaN the motion may start at any depth (only its vertical extent must fit).
/// `pivot`: the motion's turning centre (integrate_fish_motion).
inline double fit_pitch_to_tank(FishControls& c, double scale, const FishTank& tank,
                                double start_z = std::numeric_limits<double>::quiet_NaN(),
                                double pivot = fish_turning_pivot) {
  const auto fits = [&](const FishControls& m) {
    double lo = 0.0, hi = 0.0;
    fish_tank_detail::z_range(fish_tank_detail::motion_joints(m, scale, pivot), lo, hi);
    if (std::isnan(start_z)) return hi - lo <= tank.z_high() - tank.z_low();
    return start_z + lo >= tank.z_low() && start_z + hi <= tank.z_high();
  };
  if (fits(c)) return 1.0;
  const std::vector<double> pitch = c.pitch;
  double good = 0.0, bad = 1.0;
  FishControls m = c;
  for (int it = 0; it < 24; ++it) {
    const double f = 0.5 * (good + bad);
    for (std::size_t k = 0; k < pitch.size(); ++k) m.pitch[k] = f * pitch[k];
    (fits(m) ? good : bad) = f;
  }
  for (std::size_t k = 0; k < pitch.size(); ++k) c.pitch[k] = good * pitch[k];
  return good;
}

/// A start state for `c` that keeps the whole motion in the tank (see the header comment), for a
/// motion integrated with turning centre `pivot`.
inline FishState place_in_tank(const FishControls& c, double scale, const FishTank& tank, Rng& rng,
                               double pivot = fish_turning_pivot) {
  const auto joints = fish_tank_detail::motion_joints(c, scale, pivot);
  double zlo = 0.0, zhi = 0.0;
  fish_tank_detail::z_range(joints, zlo, zhi);
  FishState s;
  const double z0 = tank.z_low() - zlo, z1 = tank.z_high() - zhi;
  s.position.z() = z0 <= z1 ? uniform(rng, z0, z1) : 0.5 * (z0 + z1);
  double best_overflow = std::numeric_limits<double>::infinity(), best_heading = 0.0;
  Eigen::Vector2d best_centre = Eigen::Vector2d::Zero();
  const double w = tank.half_width;
  for (int t = 0; t < std::max(1, tank.placement_tries); ++t) {
    const double psi = uniform(rng, -std::numbers::pi, std::numbers::pi);
    const double cs = std::cos(psi), sn = std::sin(psi);
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const auto& p : joints) {
      const Eigen::Vector2d q(cs * p.x() - sn * p.y(), sn * p.x() + cs * p.y());
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
    const Eigen::Vector2d from = Eigen::Vector2d::Constant(-w) - lo, to = Eigen::Vector2d::Constant(w) - hi;
    if (from.x() <= to.x() && from.y() <= to.y()) {
      s.heading = psi;
      s.position.x() = uniform(rng, from.x(), to.x());
      s.position.y() = uniform(rng, from.y(), to.y());
      return s;
    }
    const double overflow = std::max(0.0, from.x() - to.x()) + std::max(0.0, from.y() - to.y());
    if (overflow < best_overflow) best_overflow = overflow, best_heading = psi, best_centre = 0.5 * (from + to);
  }
  s.heading = best_heading;
  s.position.x() = best_centre.x();
  s.position.y() = best_centre.y();
  return s;
}

}  // namespace liex
