// Temporal resampling of a pose track to a fixed number of frames (the paper normalises every action
// to 32 frames "using linear interpolation"; here the interpolation follows each joint's group).
//
// Output frame k (k = 0 … N−1) sits at time t(k) = t_first + k·(t_last − t_first)/(N − 1), so the
// first and last output frames are the track's first and last poses exactly. Between the two input
// frames a, b that bracket t(k), with s = (t(k) − t_a)/(t_b − t_a), each joint is interpolated on the
// group its DoF mask spans:
//   full (6 DoF, e.g. the base)   the paper's SE(3) geodesic: R = R_a·exp(s·log(R_a⁻¹R_b)),
//                                 translation linear (lie/interpolation.hpp), θ = log of the result
//   rotation (3-DoF ball)         the SO(3) geodesic R_a·exp(s·log(R_a⁻¹R_b))
//   one rotation axis (yaw, …)    the angle along the shorter arc (a one-parameter subgroup: exact)
//   anything else                 linear in the joint's coordinates (yaw_pitch, translations, …)
// and the global scale linearly. A one-frame track is repeated N times.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "liex/action/pose_track.hpp"
#include "liex/kinematics/dof_mask.hpp"
#include "liex/kinematics/kinematic_model.hpp"
#include "liex/kinematics/pose.hpp"
#include "liex/lie/interpolation.hpp"
#include "liex/lie/se3.hpp"

namespace liex {

namespace resample_detail {

/// a + s·(b − a) along the shorter arc, wrapped to (−π, π].
template <class S>
S interpolate_angle(S a, S b, S s) {
  const S two_pi = S(2 * std::numbers::pi), pi = S(std::numbers::pi);
  S d = std::remainder(b - a, two_pi);  // in [−π, π]
  S v = a + s * d;
  v = std::remainder(v, two_pi);
  if (v <= -pi) v += two_pi;
  return v;
}

}  // namespace resample_detail

/// out = pose between `a` (s = 0) and `b` (s = 1), joint by joint on its group (see above).
/// `out` may alias neither `a` nor `b`. No allocation for compile-time models.
template <KinematicModel M, class DA, class DB, class DO>
void interpolate_pose(const M& model, const Eigen::MatrixBase<DA>& a, const Eigen::MatrixBase<DB>& b,
                      typename M::Scalar s, Eigen::MatrixBase<DO>& out) {
  using S = typename M::Scalar;
  using V3 = Eigen::Matrix<S, 3, 1>;
  for (int j = 0; j < model.num_joints(); ++j) {
    const DofMask mask = model.dof(j);
    const int start = model.dof_start(j), n = mask.count();
    if (n == 0) continue;
    if (mask == dof::full) {
      const SE3<S> ga = SE3<S>::exp(a.template segment<6>(start)), gb = SE3<S>::exp(b.template segment<6>(start));
      out.template segment<6>(start) = geodesic(ga, gb, s).log();
    } else if (mask == dof::rotation) {
      const SO3<S> ra = SO3<S>::exp(V3(a.template segment<3>(start))), rb = SO3<S>::exp(V3(b.template segment<3>(start)));
      out.template segment<3>(start) = geodesic(ra, rb, s).log();
    } else if (n == 1 && mask.has_rotation()) {
      out(start) = resample_detail::interpolate_angle(a(start), b(start), s);
    } else {
      out.segment(start, n) = a.segment(start, n) + s * (b.segment(start, n) - a.segment(start, n));
    }
  }
}

/// Resamples `track` to `frames` (≥ 2) frames evenly spaced in time over its span, into `out`
/// (whose buffers are reused: no allocation once `out` has held `frames` poses of this model).
/// Throws ActionSequenceError on an empty or invalid track, std::invalid_argument on frames < 2.
template <KinematicModel M>
void resample_track(const M& model, const PoseTrack<M>& track, int frames, PoseTrack<M>& out) {
  using S = typename M::Scalar;
  if (frames < 2) throw std::invalid_argument("resample_track: need at least 2 output frames, got " + std::to_string(frames));
  validate_track(model, track);
  const int n = track.size();
  if (n == 0) throw ActionSequenceError("resample_track: empty pose track");
  out.resize(model, frames);
  const double t0 = track.times.front(), t1 = track.times.back();
  int seg = 0;  // input interval [seg, seg + 1] holding the current output time
  for (int k = 0; k < frames; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    if (n == 1) {
      out.params[kk] = track.params[0];
      out.scales[kk] = track.scales[0];
      out.times[kk] = t0 + k;
      continue;
    }
    // Exact end points; interior times by linear spacing.
    const double t = k == 0 ? t0 : k == frames - 1 ? t1 : t0 + (t1 - t0) * static_cast<double>(k) / (frames - 1);
    while (seg + 2 < n && track.times[static_cast<std::size_t>(seg + 1)] <= t) ++seg;
    const auto ia = static_cast<std::size_t>(seg), ib = ia + 1;
    const double ta = track.times[ia], tb = track.times[ib];
    const S s = static_cast<S>(std::clamp((t - ta) / (tb - ta), 0.0, 1.0));
    out.times[kk] = t;
    if (s == S(0)) {
      out.params[kk] = track.params[ia];
    } else if (s == S(1)) {
      out.params[kk] = track.params[ib];
    } else {
      interpolate_pose(model, track.params[ia], track.params[ib], s, out.params[kk]);
    }
    out.scales[kk] = track.scales[ia] + s * (track.scales[ib] - track.scales[ia]);
  }
}

template <KinematicModel M>
PoseTrack<M> resample_track(const M& model, const PoseTrack<M>& track, int frames = 32) {
  PoseTrack<M> out;
  resample_track(model, track, frames, out);
  return out;
}

}  // namespace liex
