// Training a complete Lie-X estimator from a rendered data set: K initial poses per training image
// → cascade (Algorithm 2) → learned metric (SPEC §6) → PoseEstimator.
//
// The metric's training set: `perturbations_per_image` perturbed ground truths of every training
// image (the paper's n_m = 8·n_t), plus — beyond the paper — the cascade's own outputs on a held-out
// fraction of the training images that the cascade was not trained on. On its training images a
// cascade rarely shows its failure modes (e.g. a body turned the wrong way round), so without these
// the metric never learns to recognise them. Two ways to get such honest outputs:
//   metric_folds ≥ 2: cross-fitting — a cascade is trained on all folds but one and run on the
//     images of the left-out fold, for every fold; the final cascade is then trained on all images
//     (costs about one more cascade training, keeps all images for the cascade);
//   otherwise metric_holdout: a fraction of the images is kept out of the cascade's training.
// `metric_folds = 0, metric_holdout = 0` gives the paper's recipe.
// retrain_metric trains a new metric for a trained estimator's cascade (holdout mode).
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "liex/estimation/estimator.hpp"
#include "liex/learn/random_forest.hpp"
#include "liex/pipeline/dataset.hpp"

namespace liex::pipeline {

/// The head/tail check's default forest: 10 trees of depth 20, mean leaves (probabilities).
inline learn::ForestParams default_head_tail_forest() {
  learn::ForestParams f;
  f.trees = 10;
  f.tree.max_depth = 20;
  f.tree.leaf_mode = learn::LeafMode::mean;
  return f;
}

struct LieXTrainingOptions {
  int initial_poses = 6;  ///< K per training image
  InitialPoseOptions initial;
  CascadeOptions cascade;
  learn::ForestParams cascade_forest;
  MetricOptions metric;
  learn::ForestParams metric_forest;
  int metric_folds = 0;               ///< ≥ 2: cross-fitted cascade outputs for the metric (see above)
  double metric_holdout = 0.2;        ///< fraction of training images held out of the cascade (metric_folds < 2)
  int metric_outputs_per_image = 8;   ///< cascade outputs per held-out image added to the metric's set
  /// Beyond the paper: also train the head/tail check R_o (serial chains only) on the metric's
  /// training images and cascade outputs; its forest's leaves hold the mean label.
  bool head_tail_check = false;
  HeadTailCheckOptions head_tail;
  learn::ForestParams head_tail_forest = default_head_tail_forest();
  /// Beyond the paper: calibrate the area scale on the training views (calibrate_area_scale) and
  /// centre every initial pose's scale — training and estimation — on the frame's estimate
  /// (InitialPoseOptions::area_scale; a given initial.area_scale > 0 is kept as it is).
  bool scale_from_area = false;
  int threads = 0;
  std::uint64_t seed = 1;
  bool quiet = true;
};

struct TrainingReport {
  double cascade_seconds = 0, metric_seconds = 0, fold_seconds = 0, head_tail_seconds = 0;
  int cascade_images = 0, cascade_instances = 0, metric_samples = 0;
};

namespace train_detail {

/// calibrate_area_scale over the training views and their true scales.
template <KinematicModel M>
double area_scale_calibration(const RenderedDataset<M>& train) {
  std::vector<DepthView> views;
  std::vector<double> scales;
  for (const auto& ex : train.examples) {
    views.push_back(ex.view);
    scales.push_back(static_cast<double>(ex.truth_scale));
  }
  return calibrate_area_scale(views, scales, "train_lie_x: area scale calibration");
}

template <KinematicModel M>
std::vector<TrainingInstance<M>> initial_instances(const M& model, const RenderedDataset<M>& train,
                                                   const std::vector<int>& images, const LieXTrainingOptions& o) {
  std::vector<TrainingInstance<M>> instances;
  std::vector<PoseCandidate<M>> init;
  for (int e : images) {
    Rng rng = make_stream(o.seed, static_cast<std::uint64_t>(e));
    initial_poses(model, train.examples[static_cast<std::size_t>(e)].view, train.starts[static_cast<std::size_t>(e)], o.initial_poses, rng,
                  init, o.initial);
    for (auto& c : init) instances.push_back({e, c});
  }
  return instances;
}

template <KinematicModel M, class Learner>
Cascade<M, Learner> train_cascade(const M& model, const RenderedDataset<M>& train, const std::vector<int>& images,
                                  const LieXTrainingOptions& o, const std::string& name, int* instance_count = nullptr) {
  auto instances = initial_instances(model, train, images, o);
  if (instance_count) *instance_count = static_cast<int>(instances.size());
  CascadeOptions co = o.cascade;
  co.threads = o.threads;
  co.quiet = o.quiet;
  co.seed = mix_seed(o.seed ^ 0xCA5CADEull);
  co.name = name;
  learn::ForestParams cf = o.cascade_forest;
  cf.threads = o.threads;
  return Cascade<M, Learner>::train(model, train.examples, instances, co, cf);
}

/// `per` cascade outputs (from fresh initial poses) on each image of `images`, appended to `out`.
template <KinematicModel M, class Learner>
void cascade_outputs(const M& model, const Cascade<M, Learner>& cascade, const RenderedDataset<M>& train,
                     const std::vector<int>& images, const LieXTrainingOptions& o, std::vector<TrainingInstance<M>>& out) {
  const int per = std::max(1, o.metric_outputs_per_image);
  const std::size_t first = out.size();
  out.resize(first + images.size() * static_cast<std::size_t>(per));
  ThreadPool pool(o.threads);
  pool.parallel_for(0, static_cast<std::ptrdiff_t>(images.size()), [&](std::ptrdiff_t i) {
    const int e = images[static_cast<std::size_t>(i)];
    Rng rng = make_stream(mix_seed(o.seed ^ 0x4E7A1Cull), static_cast<std::uint64_t>(e));
    std::vector<PoseCandidate<M>> local;
    initial_poses(model, train.examples[static_cast<std::size_t>(e)].view, train.starts[static_cast<std::size_t>(e)], per, rng, local,
                  o.initial);
    for (int k = 0; k < per; ++k) {
      cascade.apply(model, train.examples[static_cast<std::size_t>(e)].view, local[static_cast<std::size_t>(k)]);
      out[first + static_cast<std::size_t>(i * per + k)] = {e, std::move(local[static_cast<std::size_t>(k)])};
    }
  });
}


/// The metric_holdout split of n training images: every (n / holdout)-th image is held out of the
/// cascade, so the held-out images cover the whole pose range.
inline void holdout_split(int n, double fraction, std::vector<int>& held_images, std::vector<int>& cascade_images) {
  const int holdout = fraction > 0 ? std::clamp(static_cast<int>(fraction * n), 1, n - 1) : 0;
  std::vector<char> held(static_cast<std::size_t>(n), 0);
  for (int i = 0; i < holdout; ++i) held[static_cast<std::size_t>(static_cast<long>(i) * n / holdout)] = 1;
  for (int e = 0; e < n; ++e) (held[static_cast<std::size_t>(e)] ? held_images : cascade_images).push_back(e);
}

/// The head/tail check of the options, trained on `train` and the cascade's held-out `outputs`.
template <KinematicModel M, class Learner>
HeadTailCheck<M, Learner> train_head_tail_check(const M& model, const RenderedDataset<M>& train,
                                                const std::vector<TrainingInstance<M>>& outputs, const LieXTrainingOptions& o) {
  HeadTailCheckOptions ho = o.head_tail;
  ho.seed = mix_seed(o.seed ^ 0x4EAD7A11ull);
  ho.quiet = o.quiet;
  learn::ForestParams hf = o.head_tail_forest;
  hf.threads = o.threads;
  return HeadTailCheck<M, Learner>::train(model, train.examples, ho, hf, outputs);
}

/// Trains the metric on perturbed truths plus `outputs` and assembles the estimator.
/// `metric_only`: the cascade was trained before (retrain_metric), which the summary line says.
template <KinematicModel M, class Learner>
PoseEstimator<M, Learner, Learner> finish_training(const M& model, const RenderedDataset<M>& train,
                                                   Cascade<M, Learner> cascade, std::vector<TrainingInstance<M>> outputs,
                                                   const LieXTrainingOptions& o, const EstimatorOptions& estimator_options,
                                                   TrainingReport rep, std::chrono::steady_clock::time_point t0,
                                                   TrainingReport* report, bool metric_only = false) {
  MetricOptions mo = o.metric;
  mo.seed = mix_seed(o.seed ^ 0x3E721Cull);
  mo.quiet = o.quiet;
  learn::ForestParams mf = o.metric_forest;
  mf.threads = o.threads;
  auto metric = LearnedMetric<M, Learner>::train(model, train.examples, mo, mf, outputs);
  rep.metric_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rep.metric_samples = train.size() * std::max(1, mo.perturbations_per_image) + static_cast<int>(outputs.size());
  if (!o.quiet && metric_only)
    std::fprintf(stderr, "[train] metric %.1f s (%d samples) for a trained cascade\n", rep.metric_seconds, rep.metric_samples);
  else if (!o.quiet)
    std::fprintf(stderr, "[train] cascade %.1f s (%d images, %d instances)%s, metric %.1f s (%d samples)\n",
                 rep.cascade_seconds, rep.cascade_images, rep.cascade_instances,
                 rep.fold_seconds > 0 ? (", cross-fitting " + std::to_string(static_cast<int>(rep.fold_seconds)) + " s").c_str() : "",
                 rep.metric_seconds, rep.metric_samples);
  EstimatorOptions eo = estimator_options;
  eo.initial = o.initial;
  PoseEstimator<M, Learner, Learner> estimator(model, std::move(cascade), std::move(metric), eo);
  if (o.head_tail_check) {
    const auto t1 = std::chrono::steady_clock::now();
    estimator.set_head_tail_check(train_head_tail_check<M, Learner>(model, train, outputs, o));
    rep.head_tail_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    if (!o.quiet) std::fprintf(stderr, "[train] head/tail check %.1f s\n", rep.head_tail_seconds);
  }
  if (report) *report = rep;
  return estimator;
}

}  // namespace train_detail

template <KinematicModel M, class Learner = learn::RandomForestRegressor<PoseIndexedFeature>>
PoseEstimator<M, Learner, Learner> train_lie_x(const M& model, const RenderedDataset<M>& train,
                                               const LieXTrainingOptions& options, const EstimatorOptions& estimator_options,
                                               TrainingReport* report = nullptr) {
  using namespace train_detail;
  if (train.size() == 0) throw std::invalid_argument("train_lie_x: empty training set");
  const int n = train.size();
  LieXTrainingOptions o = options;
  if (o.scale_from_area && !(o.initial.area_scale > 0)) o.initial.area_scale = area_scale_calibration(train);
  const std::string name = o.cascade.name;
  TrainingReport rep;
  if (!o.quiet && o.initial.area_scale > 0)
    std::fprintf(stderr, "[train] initial scales centred on the area estimate (k = %.4f mm per unit scale)\n", o.initial.area_scale);
  std::vector<TrainingInstance<M>> outputs;
  std::vector<int> cascade_images;
  auto t0 = std::chrono::steady_clock::now();
  double fold_seconds = 0;
  if (o.metric_folds >= 2) {
    // Image e belongs to fold e mod k: each fold spans the whole pose range.
    const int k = std::min(o.metric_folds, n);
    for (int f = 0; f < k; ++f) {
      std::vector<int> in, out;
      for (int e = 0; e < n; ++e) (e % k == f ? out : in).push_back(e);
      if (in.empty() || out.empty()) continue;
      LieXTrainingOptions fo = o;
      fo.seed = mix_seed(o.seed ^ (0xF01Dull + static_cast<std::uint64_t>(f)));
      const auto fold_cascade = train_cascade<M, Learner>(model, train, in, fo, name + " fold " + std::to_string(f + 1));
      cascade_outputs(model, fold_cascade, train, out, o, outputs);
    }
    fold_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (int e = 0; e < n; ++e) cascade_images.push_back(e);
  } else {
    std::vector<int> held_images;
    holdout_split(n, o.metric_holdout, held_images, cascade_images);
    auto cascade = train_cascade<M, Learner>(model, train, cascade_images, o, name, &rep.cascade_instances);
    rep.cascade_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rep.cascade_images = static_cast<int>(cascade_images.size());
    t0 = std::chrono::steady_clock::now();
    cascade_outputs(model, cascade, train, held_images, o, outputs);
    return finish_training(model, train, std::move(cascade), std::move(outputs), o, estimator_options, rep, t0, report);
  }
  auto cascade = train_cascade<M, Learner>(model, train, cascade_images, o, name, &rep.cascade_instances);
  rep.cascade_images = n;
  rep.cascade_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() - fold_seconds;
  rep.fold_seconds = fold_seconds;
  return finish_training(model, train, std::move(cascade), std::move(outputs), o, estimator_options, rep,
                         std::chrono::steady_clock::now(), report);
}

namespace train_detail {

/// What retrain_metric and retrain_head_tail share: the checks, the options with `trained`'s
/// initial-pose options (`o`), the number of images the cascade was trained on, and the cascade's
/// outputs on the held-out images (chosen as train_lie_x chose them).
template <KinematicModel M, class Learner>
std::vector<TrainingInstance<M>> held_out_outputs(const M& model, const RenderedDataset<M>& train,
                                                  const PoseEstimator<M, Learner, Learner>& trained,
                                                  const LieXTrainingOptions& options, const std::string& what,
                                                  LieXTrainingOptions& o, int& cascade_image_count) {
  if (train.size() == 0) throw std::invalid_argument(what + ": empty training set");
  if (options.metric_folds >= 2)
    throw std::invalid_argument(what + ": metric_folds " + std::to_string(options.metric_folds) +
                                " (cross-fitting) needs the fold cascades, which a trained estimator does not keep");
  o = options;
  o.initial = trained.options().initial;
  std::vector<int> held_images, cascade_images;
  holdout_split(train.size(), o.metric_holdout, held_images, cascade_images);
  cascade_image_count = static_cast<int>(cascade_images.size());
  std::vector<TrainingInstance<M>> outputs;
  cascade_outputs(model, trained.cascade(), train, held_images, o, outputs);
  return outputs;
}

}  // namespace train_detail

/// A new learned metric for the cascade of an estimator trained by train_lie_x (holdout mode),
/// e.g. to try metric options without training the cascade again. `train` must be the data set the
/// cascade was trained on: the held-out images are chosen as train_lie_x chose them, and the
/// cascade's outputs on them start from `trained`'s initial-pose options (its area calibration
/// included). With the options of the original training the result is that estimator, byte for
/// byte. Cross-fitted estimators (metric_folds ≥ 2) would need their fold cascades: rejected.
template <KinematicModel M, class Learner>
PoseEstimator<M, Learner, Learner> retrain_metric(const M& model, const RenderedDataset<M>& train,
                                                  const PoseEstimator<M, Learner, Learner>& trained,
                                                  const LieXTrainingOptions& options, TrainingReport* report = nullptr) {
  using namespace train_detail;
  TrainingReport rep;
  LieXTrainingOptions o;
  const auto t0 = std::chrono::steady_clock::now();
  auto outputs = held_out_outputs(model, train, trained, options, "retrain_metric", o, rep.cascade_images);
  return finish_training(model, train, trained.cascade(), std::move(outputs), o, trained.options(), rep, t0, report,
                         /*metric_only=*/true);
}

/// A new head/tail check for the cascade and metric of an estimator trained by train_lie_x
/// (holdout mode), on the cascade outputs retrain_metric would use; the cascade and the metric are
/// kept as they are. With the options of the original training the check is the one it trained.
template <KinematicModel M, class Learner>
PoseEstimator<M, Learner, Learner> retrain_head_tail(const M& model, const RenderedDataset<M>& train,
                                                     const PoseEstimator<M, Learner, Learner>& trained,
                                                     const LieXTrainingOptions& options, TrainingReport* report = nullptr) {
  using namespace train_detail;
  TrainingReport rep;
  LieXTrainingOptions o;
  const auto t0 = std::chrono::steady_clock::now();
  const auto outputs = held_out_outputs(model, train, trained, options, "retrain_head_tail", o, rep.cascade_images);
  auto estimator = trained;
  estimator.set_head_tail_check(train_head_tail_check<M, Learner>(model, train, outputs, o));
  rep.head_tail_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!o.quiet) std::fprintf(stderr, "[train] head/tail check %.1f s for a trained cascade and metric\n", rep.head_tail_seconds);
  if (report) *report = rep;
  return estimator;
}

}  // namespace liex::pipeline
