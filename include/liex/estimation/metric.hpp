// The learned internal evaluation metric R_m (paper "Learning the Internal Evaluation Metric",
// SPEC §6): a regressor that predicts, from the image and a candidate pose, the candidate's average
// joint error (mm). Its features are pose-indexed depth differences anchored at any of the
// candidate's joints. It is trained on n_m = 8 × n_t perturbed ground-truth poses labelled with their
// true average joint error; at test time it picks the best of the K_t candidates, and its prediction
// is the frame's confidence.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <stdexcept>
#include <vector>

#include "liex/estimation/cascade.hpp"
#include "liex/kinematics/fitting.hpp"

namespace liex {

/// How ground-truth poses are perturbed for the metric's training set. Each sample draws a
/// magnitude m ~ U(0, 1)^power and perturbs the base translation (σ = m·translation_mm per axis, the
/// out-of-plane axis halved), the in-plane angle (σ = m·rotation_rad), every joint DoF angle
/// (σ = m·joint_rad) and the scale (×exp(N(0, (m·scale_log)²))), so labels span near-perfect to
/// clearly wrong poses, as the cascade's candidates do. With probability `uniform_rotation` the
/// in-plane angle is instead uniform on (−π, π): the cascade's typical failure is a body turned the
/// wrong way round, which small perturbations never show the metric; such turns are about the body's
/// centroid. Beyond the paper, with probability `reversed` (serial chains only, e.g. mouse and fish)
/// the base pose is instead the skeleton fitted, at the true scale, to the true joints taken in
/// reverse order: a body lying on the true one but with head and tail swapped — the cascade's
/// typical wrong-way-round output fits the silhouette like that, which a turned truth does not.
struct PerturbationOptions {
  double translation_mm = 10.0;
  double rotation_rad = 0.8;
  double uniform_rotation = 0.25;
  double reversed = 0.0;
  double joint_rad = 0.35;
  double scale_log = 0.06;
  double power = 1.5;
};

/// Whether joint j's parent is j − 1 for every j ≥ 1 (a serial chain from the base).
template <KinematicModel M>
bool is_serial_chain(const M& model) {
  for (int j = 1; j < model.num_joints(); ++j)
    if (model.parent(j) != j - 1) return false;
  return true;
}

/// The pose at `scale` whose joints best fit those of (truth, scale) in reverse order (joint j on
/// true joint J − 1 − j): the same body with head and tail swapped. The base frame's z axis keeps
/// the truth's side up. Serial chains only.
template <KinematicModel M>
typename M::Params reversed_pose(const M& model, const typename M::Params& truth, typename M::Scalar scale) {
  using S = typename M::Scalar;
  if (!is_serial_chain(model)) throw std::invalid_argument("reversed_pose: the skeleton is not a serial chain");
  const PoseCandidate<M> t(model, truth, scale);
  const int n = model.num_joints();
  std::vector<typename M::Vector3> target(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) target[static_cast<std::size_t>(j)] = t.position(n - 1 - j);
  FitOptions<S> fo;
  fo.fit_scale = false;
  fo.initial_scale = scale;
  fo.up = base_transform(model, truth).rotation().col(2);
  return fit_pose(model, std::span<const typename M::Vector3>(target), fo).params;
}

template <KinematicModel M>
PoseCandidate<M> perturb_pose(const M& model, const typename M::Params& truth, typename M::Scalar truth_scale,
                              const PerturbationOptions& o, Rng& rng) {
  using S = typename M::Scalar;
  const double m = std::pow(uniform01(rng), o.power);
  // No draw for the reversal when it is off, so the paper's recipe keeps its random stream.
  const bool reversed = o.reversed > 0 && uniform01(rng) < o.reversed;
  typename M::Params p = reversed ? reversed_pose(model, truth, truth_scale) : truth;
  SE3<S> base = base_transform(model, p);
  const bool turned = !reversed && uniform01(rng) < o.uniform_rotation;
  if (turned) {
    // Turn the whole body in the image plane about its centroid (not about the base joint), as the
    // cascade's "right place, wrong way round" candidates are.
    const PoseCandidate<M> t(model, truth, truth_scale);
    typename M::Vector3 centre = M::Vector3::Zero();
    for (int j = 0; j < model.num_joints(); ++j) centre += t.position(j);
    centre /= static_cast<S>(model.num_joints());
    const typename M::Vector3 axis = base.rotation().col(2);
    const SO3<S> turn = SO3<S>::exp(axis * static_cast<S>(uniform<double>(rng, -std::numbers::pi, std::numbers::pi)));
    base = SE3<S>(turn, centre - turn * centre) * base;
  }
  Twist<S> d = Twist<S>::Zero();
  d(2) = static_cast<S>(m * o.rotation_rad * standard_normal<double>(rng));  // in-plane, object frame
  for (int k = 0; k < 3; ++k)
    d(3 + k) = static_cast<S>(m * o.translation_mm * (k == 2 ? 0.5 : 1.0) * standard_normal<double>(rng));
  set_base_transform(model, p, base * SE3<S>::exp(d));
  for (int j = 1; j < model.num_joints(); ++j) {
    const DofMask mask = model.dof(j);
    int k = 0;
    for (int comp : mask.components()) {
      const double sigma = comp < 3 ? o.joint_rad : o.translation_mm * 0.1;
      p(model.dof_start(j) + k++) += static_cast<S>(m * sigma * standard_normal<double>(rng));
    }
  }
  const S scale = truth_scale * static_cast<S>(std::exp(m * o.scale_log * standard_normal<double>(rng)));
  return PoseCandidate<M>(model, p, scale);
}

/// A one-output pose-indexed learner (anchors: all joints) applied to several candidates, up to
/// learn::kQueryBatch at once so that their tree walks overlap. `anchors` is scratch of
/// min(n, kQueryBatch) × num_joints entries; out[i] receives candidate i's prediction.
template <KinematicModel M, class Learner>
void predict_candidates(const Learner& learner, const M& model, const DepthView& view,
                        std::span<const PoseCandidate<M>* const> candidates, FeatureAnchor* anchors, float* out,
                        std::size_t* visited = nullptr) {
  constexpr int kBatch = learn::kQueryBatch;
  const int joints = model.num_joints();
  PoseFeatureEvaluator evals[kBatch];
  for (std::size_t first = 0; first < candidates.size(); first += kBatch) {
    const int n = static_cast<int>(std::min<std::size_t>(kBatch, candidates.size() - first));
    for (int i = 0; i < n; ++i) {
      FeatureAnchor* a = anchors + static_cast<std::ptrdiff_t>(i) * joints;
      for (int j = 0; j < joints; ++j) a[j] = candidates[first + static_cast<std::size_t>(i)]->anchor(j);
      evals[i] = PoseFeatureEvaluator{&view, a};
    }
    learn::predict_many(learner, n, evals, out + first, visited);
  }
}

struct MetricOptions {
  int perturbations_per_image = 8;  ///< n_m / n_t
  PerturbationOptions perturbation;
  OffsetSampling sampling;          ///< `anchors` is set to the joint count
  std::uint64_t seed = 1;
  bool quiet = true;
};

template <KinematicModel M, class Learner>
  requires learn::TrainableRegressor<Learner, PoseIndexedFeatureSpace>
class LearnedMetric {
 public:
  LearnedMetric() = default;
  explicit LearnedMetric(Learner model) : model_(std::move(model)) {}

  /// Predicted average joint error (mm) of candidate `c`; `anchors` is scratch of num_joints entries.
  float predict(const M& model, const DepthView& view, const PoseCandidate<M>& c, FeatureAnchor* anchors,
                std::size_t* visited = nullptr) const {
    const PoseCandidate<M>* one = &c;
    float out = 0;
    predict_batch(model, view, std::span<const PoseCandidate<M>* const>(&one, 1), anchors, &out, visited);
    return out;
  }

  /// Candidates scored together by predict_batch.
  static constexpr int kBatch = learn::kQueryBatch;

  /// predict() for several candidates (the same values), up to kBatch at once so that their tree
  /// walks overlap (learn::predict_many). `anchors` is scratch of min(n, kBatch) × num_joints
  /// entries; errors[i] receives candidate i's prediction.
  void predict_batch(const M& model, const DepthView& view, std::span<const PoseCandidate<M>* const> candidates,
                     FeatureAnchor* anchors, float* errors, std::size_t* visited = nullptr) const {
    predict_candidates(model_, model, view, candidates, anchors, errors, visited);
  }

  /// Trains on `perturbations_per_image` perturbed truths per example and, when given, on the
  /// cascade's own outputs on the training set (`cascade_outputs`, e.g. the instances returned by
  /// Cascade::train) — realistic candidates including the cascade's failure modes.
  static LearnedMetric train(const M& model, std::span<const TrainingExample<M>> examples, const MetricOptions& o,
                             typename Learner::Params lp,
                             std::span<const TrainingInstance<M>> cascade_outputs = {}) {
    if (examples.empty()) throw std::invalid_argument("metric: no training examples");
    OffsetSampling sampling = o.sampling;
    sampling.anchors = model.num_joints();
    PoseIndexedFeatureSpace fs(sampling);
    const int per = std::max(1, o.perturbations_per_image);
    const auto n = static_cast<int>(examples.size()) * per + static_cast<int>(cascade_outputs.size());
    fs.reserve(static_cast<std::size_t>(n));
    Eigen::MatrixXf labels(1, n);
    int i = 0;
    for (std::size_t e = 0; e < examples.size(); ++e) {
      Rng rng = make_stream(o.seed, e);
      for (int k = 0; k < per; ++k, ++i) {
        const auto c = perturb_pose(model, examples[e].truth_params, examples[e].truth_scale, o.perturbation, rng);
        fs.add(&examples[e].view);
        for (int j = 0; j < model.num_joints(); ++j) fs.anchor(i, j) = c.anchor(j);
        labels(0, i) = static_cast<float>(mean_joint_distance(model, c.frames, examples[e].truth));
      }
    }
    for (const auto& in : cascade_outputs) {
      const auto& ex = examples[static_cast<std::size_t>(in.example)];
      fs.add(&ex.view);
      for (int j = 0; j < model.num_joints(); ++j) fs.anchor(i, j) = in.candidate.anchor(j);
      labels(0, i++) = static_cast<float>(mean_joint_distance(model, in.candidate.frames, ex.truth));
    }
    if (!o.quiet)
      std::fprintf(stderr, "[metric] %d candidate poses, mean true error %.2f mm\n", n, static_cast<double>(labels.mean()));
    lp.name = "metric R_m";
    return LearnedMetric(Learner::train(fs, labels, lp));
  }

  const Learner& learner() const { return model_; }

 private:
  Learner model_;
};

}  // namespace liex
