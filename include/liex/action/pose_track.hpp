// PoseTrack<M>: a time series of poses of one kinematic model, the input of the action pipeline.
//
// Frame i holds the pose parameters Θ_i (M::Params, see kinematics/pose.hpp), the global scale s_i
// and its time stamp t_i (any unit; frame indices for the datasets). Time stamps must be strictly
// increasing; gaps (frames dropped because too few joints were measured) are allowed and are
// bridged by the resampling's interpolation. Estimated poses go in directly; measured joint
// positions go through fit_pose_track (fit_sequence.hpp) first.
#pragma once

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "liex/action/action_error.hpp"
#include "liex/kinematics/kinematic_model.hpp"
#include "liex/kinematics/pose.hpp"

namespace liex {

template <KinematicModel M>
struct PoseTrack {
  using Scalar = typename M::Scalar;
  using Params = typename M::Params;

  std::vector<Params> params;
  std::vector<Scalar> scales;
  std::vector<double> times;

  int size() const { return static_cast<int>(params.size()); }
  bool empty() const { return params.empty(); }
  void clear() {
    params.clear();
    scales.clear();
    times.clear();
  }
  void reserve(std::size_t n) {
    params.reserve(n);
    scales.reserve(n);
    times.reserve(n);
  }
  void push_back(const Params& p, Scalar scale, double time) {
    params.push_back(p);
    scales.push_back(scale);
    times.push_back(time);
  }
  /// Resizes every column to n frames; new parameters are the home pose of `model`, scale 1, time i.
  void resize(const M& model, int n) {
    params.resize(static_cast<std::size_t>(n), zero_params(model));
    scales.resize(static_cast<std::size_t>(n), Scalar(1));
    const std::size_t old = times.size();
    times.resize(static_cast<std::size_t>(n));
    for (std::size_t i = old; i < times.size(); ++i) times[i] = static_cast<double>(i);
  }

  /// A track at scale `scale` with time stamps 0, 1, 2, …
  static PoseTrack from_params(const std::vector<Params>& ps, Scalar scale = Scalar(1)) {
    PoseTrack t;
    t.reserve(ps.size());
    for (std::size_t i = 0; i < ps.size(); ++i) t.push_back(ps[i], scale, static_cast<double>(i));
    return t;
  }
};

/// Throws ActionSequenceError unless `track` is consistent with `model`: equal column lengths,
/// num_dofs parameters per frame, finite parameters, scales finite and > 0, times finite and
/// strictly increasing.
template <KinematicModel M>
void validate_track(const M& model, const PoseTrack<M>& track) {
  const std::size_t n = track.params.size();
  if (track.scales.size() != n || track.times.size() != n)
    throw ActionSequenceError("pose track: " + std::to_string(n) + " poses but " + std::to_string(track.scales.size()) +
                              " scales and " + std::to_string(track.times.size()) + " time stamps");
  auto fail = [](std::size_t i, const std::string& what) {
    throw ActionSequenceError("pose track, frame " + std::to_string(i) + ": " + what);
  };
  for (std::size_t i = 0; i < n; ++i) {  // no allocation unless it fails
    if (track.params[i].size() != model.num_dofs())
      fail(i, std::to_string(track.params[i].size()) + " parameters, the model has " + std::to_string(model.num_dofs()) +
                  " DoF");
    if (!track.params[i].allFinite()) fail(i, "non-finite pose parameters");
    const double s = static_cast<double>(track.scales[i]);
    if (!(s > 0.0) || !std::isfinite(s)) fail(i, "the scale must be finite and > 0");
    if (!std::isfinite(track.times[i])) fail(i, "non-finite time stamp");
    if (i > 0 && !(track.times[i] > track.times[i - 1])) fail(i, "time stamps must increase strictly");
  }
}

}  // namespace liex
