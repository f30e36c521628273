// Running pose-estimation methods over a rendered test set: predictions, the paper's error
// measures (eval/joint_error.hpp), frames per second on one thread, forest nodes visited, and the
// learned metric's rank correlation with the true error of the candidates it scores.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "liex/estimation/estimator.hpp"
#include "liex/eval/joint_error.hpp"
#include "liex/eval/rank_correlation.hpp"
#include "liex/pipeline/dataset.hpp"

namespace liex::pipeline {

/// The ground-truth joint positions of a data set as a pose sequence (mm, camera frame).
template <KinematicModel M>
PoseSequence truth_sequence(const M& model, const RenderedDataset<M>& set) {
  PoseSequence s = PoseSequence::zeros(set.size(), model.num_joints());
  for (int f = 0; f < set.size(); ++f)
    for (int j = 0; j < model.num_joints(); ++j)
      s.frame(f).col(j) = set.examples[static_cast<std::size_t>(f)].truth[static_cast<std::size_t>(j)].translation().template cast<double>();
  return s;
}

struct MethodResult {
  std::string name;
  PoseSequence predictions;
  std::vector<float> predicted_error_mm;  ///< the method's own confidence (NaN when it has none)
  JointErrorReport errors;
  double seconds = 0;                     ///< estimation time over the test set (one thread)
  double preprocess_seconds = 0;          ///< the test set's preprocessing time (RenderedDataset::view_seconds)
  double fps = 0;                         ///< frames per second of preprocessing + estimation
  double nodes_per_frame = 0;
};

/// Total preprocessing time of a data set's frames (0 where it was not recorded).
template <KinematicModel M>
double preprocess_seconds(const RenderedDataset<M>& set) {
  double s = 0;
  for (double x : set.view_seconds) s += x;
  return s;
}

/// Mean preprocessing time per frame of a data set (ms; 0 for an empty set).
template <KinematicModel M>
double preprocess_ms_per_frame(const RenderedDataset<M>& set) {
  return set.size() > 0 ? 1e3 * preprocess_seconds(set) / set.size() : 0.0;
}

/// Frames per second from the depth frame: `test`'s preprocessing plus a method's own time over it.
template <KinematicModel M>
double frames_per_second(const RenderedDataset<M>& test, double method_seconds) {
  const double total = method_seconds + preprocess_seconds(test);
  return total > 0 ? test.size() / total : 0;
}

/// Fills seconds, preprocess_seconds and fps from the method's own time over `test`.
template <KinematicModel M>
void set_timing(MethodResult& r, const RenderedDataset<M>& test, double method_seconds) {
  r.seconds = method_seconds;
  r.preprocess_seconds = preprocess_seconds(test);
  r.fps = frames_per_second(test, method_seconds);
}

/// Spearman correlation between the metric's scores and the candidates' true mean joint errors.
struct MetricAgreement {
  double spearman = 0;             ///< over all test candidates pooled
  double within_frame_spearman = 0;  ///< mean over frames of the ρ among one frame's K_t candidates
  double oracle_error_mm = 0;      ///< mean error of the best candidate in hindsight (what a perfect metric reaches)
  std::vector<double> frame_oracle_mm;  ///< per test frame: its best candidate's error
  int candidates = 0;
};

/// Runs `estimator` with `options` (threads forced to 1 for the timing) on every test frame. The
/// frames/s count the frames' preprocessing (timed when the data set was rendered) and the estimate.
/// Initial poses of frame f are drawn from make_stream(seed, f), so every method sees the same
/// initial poses. When `agreement` is given, every candidate's score and true error is collected.
template <KinematicModel M, class L1, class L2>
MethodResult run_lie_x(const std::string& name, PoseEstimator<M, L1, L2>& estimator, EstimatorOptions options,
                       const RenderedDataset<M>& test, std::uint64_t seed, const JointErrorOptions& eval_options,
                       MetricAgreement* agreement = nullptr) {
  const M& model = estimator.model();
  options.threads = 1;
  const EstimatorOptions saved = estimator.options();
  estimator.set_options(options);
  MethodResult r;
  r.name = name;
  r.predictions = PoseSequence::zeros(test.size(), model.num_joints());
  r.predicted_error_mm.resize(static_cast<std::size_t>(test.size()));
  EstimatorWorkspace<M> ws;
  std::size_t nodes = 0;
  std::vector<double> scores, truths;
  if (agreement) agreement->frame_oracle_mm.clear();
  double seconds = 0, oracle = 0, within = 0;
  int within_frames = 0;
  for (int f = 0; f < test.size(); ++f) {
    const auto& ex = test.examples[static_cast<std::size_t>(f)];
    Rng rng = make_stream(seed, static_cast<std::uint64_t>(f));
    const auto t0 = std::chrono::steady_clock::now();
    const auto res = estimator.estimate_view(ex.view, test.starts[static_cast<std::size_t>(f)], rng, ws);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    nodes += res.nodes_visited;
    r.predicted_error_mm[static_cast<std::size_t>(f)] = res.predicted_error_mm;
    for (int j = 0; j < model.num_joints(); ++j)
      r.predictions.frame(f).col(j) = res.positions[static_cast<std::size_t>(j)].template cast<double>();
    if (agreement) {
      const std::size_t first = scores.size();
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < ws.candidates.size(); ++k) {
        scores.push_back(ws.scores[k]);
        truths.push_back(static_cast<double>(mean_joint_distance(model, ws.candidates[k].frames, ex.truth)));
        best = std::min(best, truths.back());
      }
      oracle += best;
      agreement->frame_oracle_mm.push_back(best);
      const double rho = spearman_correlation(std::span<const double>(scores).subspan(first),
                                              std::span<const double>(truths).subspan(first));
      if (std::isfinite(rho)) within += rho, ++within_frames;
    }
  }
  estimator.set_options(saved);
  set_timing(r, test, seconds);
  r.nodes_per_frame = test.size() > 0 ? static_cast<double>(nodes) / test.size() : 0;
  r.errors = evaluate_joint_errors(truth_sequence(model, test), r.predictions, eval_options);
  if (agreement) {
    agreement->spearman = spearman_correlation(scores, truths);
    agreement->candidates = static_cast<int>(scores.size());
    agreement->oracle_error_mm = test.size() > 0 ? oracle / test.size() : 0;
    agreement->within_frame_spearman = within_frames > 0 ? within / within_frames : 0;
  }
  return r;
}

/// Any other method: `estimate(example, start, positions_out)` writes the joint positions of one
/// frame (a JointArray of M::Vector3) and returns the nodes it visited.
template <KinematicModel M, class Estimate>
MethodResult run_method(const std::string& name, const M& model, const RenderedDataset<M>& test, Estimate&& estimate,
                        const JointErrorOptions& eval_options) {
  MethodResult r;
  r.name = name;
  r.predictions = PoseSequence::zeros(test.size(), model.num_joints());
  r.predicted_error_mm.assign(static_cast<std::size_t>(test.size()), std::numeric_limits<float>::quiet_NaN());
  auto positions = make_joint_array<typename M::Vector3>(model, M::Vector3::Zero());
  std::size_t nodes = 0;
  double seconds = 0;
  for (int f = 0; f < test.size(); ++f) {
    const auto t0 = std::chrono::steady_clock::now();
    nodes += estimate(test.examples[static_cast<std::size_t>(f)], test.starts[static_cast<std::size_t>(f)], positions);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (int j = 0; j < model.num_joints(); ++j)
      r.predictions.frame(f).col(j) = positions[static_cast<std::size_t>(j)].template cast<double>();
  }
  set_timing(r, test, seconds);
  r.nodes_per_frame = test.size() > 0 ? static_cast<double>(nodes) / test.size() : 0;
  r.errors = evaluate_joint_errors(truth_sequence(model, test), r.predictions, eval_options);
  return r;
}

}  // namespace liex::pipeline
