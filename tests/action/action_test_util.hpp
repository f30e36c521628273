// Synthetic pose tracks for the action tests: smooth random motion of any kinematic model, and two
// kinds of fish swimming (straight "scoot" and turning), plus FK "measurements" of a track and a
// fish track's head position.
#pragma once

#include <cmath>
#include <numbers>
#include <vector>

#include <Eigen/Core>

#include "liex/action/pose_track.hpp"
#include "liex/io/pose_sequence.hpp"
#include "liex/kinematics/forward_kinematics.hpp"
#include "liex/kinematics/kinematic_model.hpp"
#include "liex/kinematics/pose.hpp"
#include "liex/lie/se3.hpp"
#include "liex/skeletons/fish.hpp"
#include "liex/util/random.hpp"

namespace action_test {

inline constexpr double pi = std::numbers::pi;

/// A smooth random track: the base moves along a one-parameter subgroup g0·exp(t·ξ) from a random
/// start; every other DoF coordinate follows a + b·sin(w·t + φ) (angles within ±0.8 rad).
template <liex::KinematicModel M>
liex::PoseTrack<M> smooth_random_track(const M& model, int frames, liex::Rng& rng, double base_extent = 300.0) {
  using S = typename M::Scalar;
  const liex::SE3<S> g0 = liex::SE3<S>::sample_uniform(rng, static_cast<S>(base_extent));
  liex::Twist<S> xi;
  for (int i = 0; i < 3; ++i) xi(i) = static_cast<S>(liex::uniform(rng, -0.05, 0.05));
  for (int i = 3; i < 6; ++i) xi(i) = static_cast<S>(liex::uniform(rng, -10.0, 10.0));
  const int nd = model.num_dofs();
  std::vector<double> a(static_cast<std::size_t>(nd)), b(a), w(a), ph(a);
  for (int d = 0; d < nd; ++d) {
    a[static_cast<std::size_t>(d)] = liex::uniform(rng, -0.4, 0.4);
    b[static_cast<std::size_t>(d)] = liex::uniform(rng, 0.0, 0.4);
    w[static_cast<std::size_t>(d)] = liex::uniform(rng, 0.05, 0.4);
    ph[static_cast<std::size_t>(d)] = liex::uniform(rng, -pi, pi);
  }
  liex::PoseTrack<M> t;
  for (int k = 0; k < frames; ++k) {
    typename M::Params p = liex::zero_params(model);
    for (int d = 0; d < nd; ++d) {
      const auto i = static_cast<std::size_t>(d);
      p(d) = static_cast<S>(a[i] + b[i] * std::sin(w[i] * k + ph[i]));
    }
    liex::set_joint_twist(model, p, 0, (g0 * liex::SE3<S>::exp(static_cast<S>(k) * xi)).log());
    t.push_back(p, model.scale(), static_cast<double>(k));
  }
  return t;
}

/// A swimming fish: kind 0 = scoot (straight, a travelling wave along the body), kind 1 = turn (the
/// heading turns by 90°–150°, the body bent into the turn). Random start pose (rotated mostly about
/// the camera axis, tilted a little), speed, amplitude and phase.
inline liex::PoseTrack<liex::FishSkeleton> fish_track(const liex::FishSkeleton& fish, int frames, int kind, liex::Rng& rng) {
  using liex::SE3d;
  using liex::SO3d;
  const SE3d g0(SO3d::rot_z(liex::uniform(rng, -pi, pi)) * SO3d::rot_x(liex::uniform(rng, -0.2, 0.2)),
                Eigen::Vector3d(liex::uniform(rng, -50, 50), liex::uniform(rng, -50, 50), liex::uniform(rng, -5, 5)));
  const double speed = liex::uniform(rng, 0.3, 1.0) * 30.0 / frames;  // mm per frame (≈ a body length per action)
  const double amp = liex::uniform(rng, 0.05, 0.15), phase = liex::uniform(rng, -pi, pi);
  const double turn = (kind == 1 ? liex::uniform(rng, 0.5, 0.85) * pi : 0.0) * (liex::uniform01(rng) < 0.5 ? -1 : 1);
  liex::PoseTrack<liex::FishSkeleton> t;
  SE3d g = g0;
  for (int k = 0; k < frames; ++k) {
    liex::FishSkeleton::Params p = liex::FishSkeleton::Params::Zero();
    const double u = static_cast<double>(k) / (frames - 1);
    for (int j = 1; j <= 19; ++j) {
      const double wave = amp * std::sin(2 * pi * (2.0 * u - 0.05 * j) + phase);
      const double bend = kind == 1 ? 0.6 * turn / 19.0 * std::sin(pi * u) : 0.0;
      p(liex::FishSkeleton::dof_start(j)) = wave * j / 19.0 + bend;
    }
    liex::set_joint_twist(fish, p, 0, g.log());
    t.push_back(p, 1.0, static_cast<double>(k));
    // Swim forward along the head's −y (the body extends along +y from the head) and turn.
    liex::Twist<double> step = liex::Twist<double>::Zero();
    step(2) = turn / (frames - 1);
    step(4) = -speed;
    g = g * SE3d::exp(step);
  }
  return t;
}

/// Joint positions of every pose (model joint order, mm).
template <liex::KinematicModel M>
liex::PoseSequence measure(const M& model, const liex::PoseTrack<M>& track) {
  liex::PoseSequence s = liex::PoseSequence::zeros(track.size(), model.num_joints());
  for (int k = 0; k < track.size(); ++k) {
    const auto pos = liex::joint_positions(model, track.params[static_cast<std::size_t>(k)]);
    for (int j = 0; j < model.num_joints(); ++j)
      s.frame(k).col(j) = pos[static_cast<std::size_t>(j)].template cast<double>();
  }
  return s;
}

/// The same track with one rigid motion A applied to every frame (base → A·base).
template <liex::KinematicModel M>
liex::PoseTrack<M> transformed(const M& model, liex::PoseTrack<M> track, const liex::SE3<typename M::Scalar>& a) {
  for (auto& p : track.params) liex::set_joint_twist(model, p, 0, (a * liex::base_transform(model, p)).log());
  return track;
}

/// The head (base joint) position of frame `k` of a fish track.
inline Eigen::Vector3d fish_head(const liex::PoseTrack<liex::FishSkeleton>& t, int k) {
  return liex::base_transform(liex::FishSkeleton(), t.params[static_cast<std::size_t>(k)]).translation();
}

}  // namespace action_test
