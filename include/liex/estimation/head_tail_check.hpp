// The head/tail check R_o (beyond the paper): a pose-indexed forest that predicts, from the image
// and a candidate pose of a serial-chain body (mouse, fish), the probability that the candidate
// lies on the body with head and tail swapped.
//
// Why: on a straight, level body the two ends of the silhouette differ only in their taper, so the
// cascade often ends a candidate the wrong way round on a body it otherwise fits, and the learned
// metric R_m, which regresses the average joint error over every kind of candidate, misranks such
// candidates (the mouse's largest errors, docs/pipeline-results.md). This forest spends all of its
// capacity on that one question. Its training set pairs, for every training image, perturbed
// truths (label 0) with the same perturbations of the reversed truth (reversed_pose, label 1), plus
// the cascade's held-out outputs labelled by whether they lie nearer the reversed truth than the
// truth. Its leaves hold the mean label, so the forest's output is a probability p.
//
// At estimation the metric's prediction m of each candidate becomes the expected error
//     m + p · max(0, E_rev − m),
// E_rev the mean true error of the reversed training poses: a candidate that is probably reversed
// is expected to be as wrong as a reversed body, whatever R_m predicted for it.
#pragma once

#include <algorithm>
#include <cstdio>
#include <span>
#include <stdexcept>

#include "liex/estimation/metric.hpp"

namespace liex {

struct HeadTailCheckOptions {
  int pairs_per_image = 4;  ///< perturbed truths and as many perturbed reversed truths per image
  /// Small perturbations: the check ranks candidates that already fit the silhouette.
  PerturbationOptions perturbation{.translation_mm = 4.0,
                                   .rotation_rad = 0.2,
                                   .uniform_rotation = 0.0,
                                   .reversed = 0.0,
                                   .joint_rad = 0.15,
                                   .scale_log = 0.04,
                                   .power = 1.5};
  OffsetSampling sampling;  ///< `anchors` is set to the joint count
  std::uint64_t seed = 1;
  bool quiet = true;
};

/// The expected error of a candidate whose metric prediction is `metric_mm` and whose probability
/// of being reversed is `p_reversed`, when reversed bodies are `reversed_mm` wrong on average.
inline float expected_error_mm(float metric_mm, float p_reversed, float reversed_mm) {
  return metric_mm + p_reversed * std::max(0.0f, reversed_mm - metric_mm);
}

template <KinematicModel M, class Learner>
  requires learn::TrainableRegressor<Learner, PoseIndexedFeatureSpace>
class HeadTailCheck {
 public:
  HeadTailCheck() = default;
  HeadTailCheck(Learner model, float reversed_mm) : model_(std::move(model)), reversed_mm_(reversed_mm) {}

  /// P(reversed) of each candidate (p[i] for candidates[i]); `anchors` as for LearnedMetric::predict_batch.
  void predict_batch(const M& model, const DepthView& view, std::span<const PoseCandidate<M>* const> candidates,
                     FeatureAnchor* anchors, float* p, std::size_t* visited = nullptr) const {
    predict_candidates(model_, model, view, candidates, anchors, p, visited);
    for (std::size_t i = 0; i < candidates.size(); ++i) p[i] = std::clamp(p[i], 0.0f, 1.0f);
  }

  /// E_rev: the mean true error (mm) of the reversed poses the check was trained on.
  float reversed_error_mm() const { return reversed_mm_; }
  const Learner& learner() const { return model_; }

  /// Trains on `pairs_per_image` (perturbed truth, perturbed reversed truth) pairs per example and
  /// on `cascade_outputs` (labelled 1 when nearer the reversed truth). Serial chains only.
  static HeadTailCheck train(const M& model, std::span<const TrainingExample<M>> examples, const HeadTailCheckOptions& o,
                             typename Learner::Params lp, std::span<const TrainingInstance<M>> cascade_outputs = {}) {
    if (examples.empty()) throw std::invalid_argument("head/tail check: no training examples");
    if (!is_serial_chain(model)) throw std::invalid_argument("head/tail check: the skeleton is not a serial chain");
    using S = typename M::Scalar;
    OffsetSampling sampling = o.sampling;
    sampling.anchors = model.num_joints();
    PoseIndexedFeatureSpace fs(sampling);
    const int per = std::max(1, o.pairs_per_image);
    const auto n = static_cast<int>(examples.size()) * 2 * per + static_cast<int>(cascade_outputs.size());
    fs.reserve(static_cast<std::size_t>(n));
    Eigen::MatrixXf labels(1, n);
    std::vector<PoseCandidate<M>> reversed(examples.size());
    double reversed_sum = 0;
    int reversed_count = 0, i = 0;
    const auto add = [&](const TrainingExample<M>& ex, const PoseCandidate<M>& c, bool is_reversed) {
      fs.add(&ex.view);
      for (int j = 0; j < model.num_joints(); ++j) fs.anchor(i, j) = c.anchor(j);
      labels(0, i++) = is_reversed ? 1.0f : 0.0f;
      if (is_reversed) {
        reversed_sum += static_cast<double>(mean_joint_distance(model, c.frames, ex.truth));
        ++reversed_count;
      }
    };
    PerturbationOptions forward = o.perturbation, backward = o.perturbation;
    forward.reversed = 0;
    backward.reversed = 1;
    for (std::size_t e = 0; e < examples.size(); ++e) {
      const auto& ex = examples[e];
      reversed[e] = PoseCandidate<M>(model, reversed_pose(model, ex.truth_params, ex.truth_scale), ex.truth_scale);
      Rng rng = make_stream(o.seed, e);
      for (int k = 0; k < per; ++k) {
        add(ex, perturb_pose(model, ex.truth_params, ex.truth_scale, forward, rng), false);
        add(ex, perturb_pose(model, ex.truth_params, ex.truth_scale, backward, rng), true);
      }
    }
    int outputs_reversed = 0;
    for (const auto& in : cascade_outputs) {
      const auto e = static_cast<std::size_t>(in.example);
      const S to_truth = mean_joint_distance(model, in.candidate.frames, examples[e].truth);
      const S to_reversed = mean_joint_distance(model, in.candidate.frames, reversed[e].frames);
      const bool r = to_reversed < to_truth;
      outputs_reversed += r ? 1 : 0;
      add(examples[e], in.candidate, r);
    }
    const float reversed_mm = reversed_count > 0 ? static_cast<float>(reversed_sum / reversed_count) : 0.0f;
    if (!o.quiet)
      std::fprintf(stderr, "[head/tail] %d candidate poses (%d reversed cascade outputs of %zu), reversed poses %.2f mm off\n",
                   n, outputs_reversed, cascade_outputs.size(), static_cast<double>(reversed_mm));
    lp.name = "head/tail check R_o";
    return HeadTailCheck(Learner::train(fs, labels, lp), reversed_mm);
  }

 private:
  Learner model_;
  float reversed_mm_ = 0;
};

}  // namespace liex
