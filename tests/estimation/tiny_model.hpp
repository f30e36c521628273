// A tiny trained mouse estimator (seconds to train, also under ASan) for the model-file tests and the
// liex-estimate test fixture: ~40 rendered frames, K = 3 initial poses, C = 2 rounds, 2 trees of
// depth 6 per stage, a 2-tree metric.
#pragma once

#include <vector>

#include <liex/estimation/estimator.hpp>
#include <liex/learn/random_ferns.hpp>
#include <liex/learn/random_forest.hpp>
#include <liex/skeletons/mouse.hpp>

#include "estimation/rendered_set.hpp"

namespace liex_test {

using TinyModel = liex::MouseSkeleton;
using TinyForest = liex::learn::RandomForestRegressor<liex::PoseIndexedFeature>;
using TinyFerns = liex::learn::RandomFernRegressor<liex::PoseIndexedFeature>;
using TinyEstimator = liex::PoseEstimator<TinyModel, TinyForest, TinyForest>;

inline liex::ObjectViewOptions tiny_mouse_view() { return mouse_view(); }

inline liex::learn::ForestParams tiny_forest_params() {
  liex::learn::ForestParams fp;
  fp.trees = 2;
  fp.tree.max_depth = 6;
  fp.tree.candidate_features = 20;
  fp.tree.candidate_thresholds = 6;
  fp.threads = 1;
  return fp;
}

inline liex::learn::FernParams tiny_fern_params() {
  liex::learn::FernParams p;
  p.ferns = 4;
  p.depth = 4;
  p.candidate_features = 20;
  p.threads = 1;
  return p;
}

/// K initial poses of every example of `set` as training instances.
inline std::vector<liex::TrainingInstance<TinyModel>> tiny_instances(const TinyModel& model,
                                                                     const RenderedSet<TinyModel>& set, int k,
                                                                     std::uint64_t seed) {
  std::vector<liex::TrainingInstance<TinyModel>> instances;
  std::vector<liex::PoseCandidate<TinyModel>> init;
  liex::Rng rng(seed);
  for (std::size_t e = 0; e < set.examples.size(); ++e) {
    liex::initial_poses(model, set.starts[e], k, rng, init);
    for (auto& c : init) instances.push_back({static_cast<int>(e), c});
  }
  return instances;
}

template <class Learner>
liex::Cascade<TinyModel, Learner> train_tiny_cascade(const TinyModel& model, const RenderedSet<TinyModel>& set,
                                                     const typename Learner::Params& params) {
  auto instances = tiny_instances(model, set, 3, 3);
  liex::CascadeOptions co;
  co.rounds = 2;
  co.threads = 1;
  return liex::Cascade<TinyModel, Learner>::train(model, set.examples, instances, co, params);
}

inline liex::LearnedMetric<TinyModel, TinyForest> train_tiny_metric(const TinyModel& model,
                                                                   const RenderedSet<TinyModel>& set) {
  liex::MetricOptions mo;
  mo.perturbations_per_image = 4;
  return liex::LearnedMetric<TinyModel, TinyForest>::train(model, set.examples, mo, tiny_forest_params());
}

/// The tiny estimator trained on `frames` rendered mice (seed 1), K_t = 4.
inline TinyEstimator train_tiny_estimator(const TinyModel& model, const RenderedSet<TinyModel>& set) {
  liex::EstimatorOptions eo;
  eo.candidates = 4;
  eo.view = tiny_mouse_view();
  return TinyEstimator(model, train_tiny_cascade<TinyForest>(model, set, tiny_forest_params()),
                       train_tiny_metric(model, set), eo);
}

}  // namespace liex_test
