// Measured joint positions → pose track: every frame of a PoseSequence is fitted to the skeleton with
// the core's pose fitting (kinematics/fitting.hpp: Levenberg–Marquardt, NaN = missing joint), warm
// started from the previous frame.
//
// Frames with too few measured joints are dropped (their time stamps are left out, so the resampling
// interpolates across the gap): a frame is usable when it measures at least
// max(min(min_joints, A), ⌈min_joint_fraction·A⌉) joints, A = the joints measured in at least one
// frame of the sequence (so a joint that a dataset never provides does not make every frame
// unusable; its DoF then stay where the fitter's initialisation puts them).
// With common_scale (default) the sequence is fitted twice: once with a free per-frame scale, then
// again at the median of those scales, so bone lengths are constant over the sequence and the
// per-frame scale jitter of noisy sensors does not leak into the features (the second pass starts
// each frame from its first-pass pose).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "liex/action/action_error.hpp"
#include "liex/action/pose_track.hpp"
#include "liex/io/pose_sequence.hpp"
#include "liex/kinematics/fitting.hpp"
#include "liex/kinematics/kinematic_model.hpp"

namespace liex {

template <class S = double>
struct TrackFitOptions {
  /// Per-frame fitting (warm start on). 20 LM iterations: on noisy Kinect skeletons the residual is
  /// within 0.3% of the fully converged one at a fifth of the cost; clean data converges in < 10.
  FitOptions<S> fit = [] {
    FitOptions<S> f;
    f.max_iterations = 20;
    return f;
  }();
  bool common_scale = true;          ///< refit every frame at the sequence's median scale
  double min_joint_fraction = 0.5;   ///< of the joints measured anywhere in the sequence
  int min_joints = 3;
};

struct TrackFitReport {
  int frames = 0;                 ///< input frames
  int used = 0;                   ///< frames in the track
  std::vector<int> dropped;       ///< input frames left out (too few measured joints, failed fit)
  int joints_measured = 0;        ///< joints measured in at least one frame
  int min_measured = 0;           ///< joints a frame needed to be used
  double mean_rms_mm = 0.0;       ///< mean over used frames of the RMS joint residual
  double max_rms_mm = 0.0;
  double scale = std::numeric_limits<double>::quiet_NaN();  ///< the common scale (NaN without common_scale)
};

/// A sequence whose joints are in some dataset order → the model's joint order, in mm:
/// out joint columns[i] = unit_to_mm · in joint i; model joints no column maps to are NaN (missing).
/// Throws std::invalid_argument when the sequence's joint count differs from columns.size() or a
/// column is outside the model.
inline PoseSequence sequence_in_model_order(const PoseSequence& in, std::span<const int> columns, int model_joints,
                                            double unit_to_mm = 1.0) {
  if (in.joints != static_cast<int>(columns.size()))
    throw std::invalid_argument("pose sequence has " + std::to_string(in.joints) + " joints per frame, expected " +
                                std::to_string(columns.size()));
  for (int c : columns)
    if (c < 0 || c >= model_joints)
      throw std::invalid_argument("joint mapping names joint " + std::to_string(c) + " of a " +
                                  std::to_string(model_joints) + "-joint model");
  PoseSequence out = PoseSequence::zeros(in.frames, model_joints);
  out.points.setConstant(std::numeric_limits<double>::quiet_NaN());
  for (int f = 0; f < in.frames; ++f)
    for (int i = 0; i < in.joints; ++i)
      out.frame(f).col(columns[static_cast<std::size_t>(i)]) = unit_to_mm * in.joint(f, i);
  out.source_lines = in.source_lines;
  return out;
}

/// Fits every frame of `seq` (model joint order, mm, NaN = missing) and returns the usable frames as
/// a pose track (time = input frame index). Throws ActionSequenceError when no joint is measured
/// anywhere, std::invalid_argument when seq has the wrong number of joints.
template <KinematicModel M>
PoseTrack<M> fit_pose_track(const M& model, const PoseSequence& seq,
                            const TrackFitOptions<typename M::Scalar>& options = {}, TrackFitReport* report = nullptr) {
  using S = typename M::Scalar;
  using V3 = typename M::Vector3;
  const int nj = model.num_joints();
  if (seq.joints != nj)
    throw std::invalid_argument("fit_pose_track: the sequence has " + std::to_string(seq.joints) +
                                " joints per frame, the model " + std::to_string(nj));
  TrackFitReport rep;
  rep.frames = seq.frames;

  // Which joints are ever measured, and how many each frame measures.
  std::vector<int> per_frame(static_cast<std::size_t>(seq.frames), 0);
  std::vector<char> ever(static_cast<std::size_t>(nj), 0);
  for (int f = 0; f < seq.frames; ++f)
    for (int j = 0; j < nj; ++j)
      if (!seq.missing(f, j)) {
        ++per_frame[static_cast<std::size_t>(f)];
        ever[static_cast<std::size_t>(j)] = 1;
      }
  for (char e : ever) rep.joints_measured += e;
  if (seq.frames > 0 && rep.joints_measured == 0)
    throw ActionSequenceError("no joint is measured in any of the " + std::to_string(seq.frames) + " frames");
  rep.min_measured = std::max(std::min(options.min_joints, rep.joints_measured),
                              static_cast<int>(std::ceil(options.min_joint_fraction * rep.joints_measured - 1e-9)));
  rep.min_measured = std::max(rep.min_measured, 1);

  std::vector<V3> measured(static_cast<std::size_t>(nj));
  auto load = [&](int f) {
    for (int j = 0; j < nj; ++j) measured[static_cast<std::size_t>(j)] = seq.joint(f, j).template cast<S>();
    return std::span<const V3>(measured);
  };

  auto pass = [&](const FitOptions<S>& fo, PoseTrack<M>& track, std::vector<double>* scales) {
    PoseFitter<M> fitter(model, fo);
    track.clear();
    track.reserve(static_cast<std::size_t>(seq.frames));
    rep.dropped.clear();
    rep.mean_rms_mm = rep.max_rms_mm = 0.0;
    for (int f = 0; f < seq.frames; ++f) {
      if (per_frame[static_cast<std::size_t>(f)] < rep.min_measured) {
        rep.dropped.push_back(f);
        continue;
      }
      const auto& r = fitter.fit(load(f));
      const double rms = static_cast<double>(r.rms_residual);
      if (!r.params.allFinite() || !std::isfinite(static_cast<double>(r.scale)) || !(r.scale > S(0)) ||
          !std::isfinite(rms)) {
        rep.dropped.push_back(f);
        continue;
      }
      track.push_back(r.params, r.scale, static_cast<double>(f));
      if (scales) scales->push_back(static_cast<double>(r.scale));
      rep.mean_rms_mm += rms;
      rep.max_rms_mm = std::max(rep.max_rms_mm, rms);
    }
    if (!track.empty()) rep.mean_rms_mm /= track.size();
  };

  PoseTrack<M> track;
  std::vector<double> scales;
  const bool two_pass = options.common_scale && options.fit.fit_scale;
  pass(options.fit, track, two_pass ? &scales : nullptr);
  if (two_pass && !scales.empty()) {
    // Second pass at the median scale, each frame started from its first-pass pose.
    std::nth_element(scales.begin(), scales.begin() + static_cast<std::ptrdiff_t>(scales.size() / 2), scales.end());
    rep.scale = scales[scales.size() / 2];
    FitOptions<S> fixed = options.fit;
    fixed.fit_scale = false;
    fixed.initial_scale = static_cast<S>(rep.scale);
    PoseFitter<M> fitter(model, fixed);
    rep.mean_rms_mm = rep.max_rms_mm = 0.0;
    for (int i = 0; i < track.size(); ++i) {
      const auto ii = static_cast<std::size_t>(i);
      const auto& r = fitter.fit_from(load(static_cast<int>(track.times[ii])), track.params[ii], static_cast<S>(rep.scale));
      if (r.params.allFinite()) {
        track.params[ii] = r.params;
        track.scales[ii] = static_cast<S>(rep.scale);
      } else {
        track.scales[ii] = static_cast<S>(rep.scale);  // keep the first-pass pose
      }
      const double rms = static_cast<double>(r.rms_residual);
      rep.mean_rms_mm += std::isfinite(rms) ? rms : 0.0;
      rep.max_rms_mm = std::max(rep.max_rms_mm, std::isfinite(rms) ? rms : 0.0);
    }
    if (!track.empty()) rep.mean_rms_mm /= track.size();
  }
  rep.used = track.size();
  if (report) *report = std::move(rep);
  return track;
}

}  // namespace liex
