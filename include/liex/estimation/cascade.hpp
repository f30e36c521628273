// Cascaded pose regression on SE(3) (paper Algorithms 1 and 2).
//
// For each joint j with degrees of freedom, parents first (the base, then along each chain; the
// hand's five finger chains only share the base), and each round c = 1..C, a learner R_j^(c)
// predicts r_j^(c), a twist restricted to joint j's DoF, from pose-indexed depth features anchored
// at joint j's current frame; the candidate is updated by g_{Θ̃1:j} ← g_{Θ̃1:j}·exp(r̂) (Eq.
// OneStepUpdate). Training (Algorithm 2) keeps n_t × K instances — K initial poses of each training
// image — runs every trained stage on them, and trains stage (j, c) on the labels
// Δθ_j = log(g̃_{1:j}⁻¹·g_{1:j}) (Eq. deviation) of the instances as the partial model leaves them.
// The learner is a template parameter: anything modelling TrainableRegressor over
// PoseIndexedFeatureSpace (random forests, random ferns, …).
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include "liex/estimation/candidate.hpp"
#include "liex/learn/concepts.hpp"
#include "liex/util/thread_pool.hpp"

namespace liex {

/// One training image: its object-only depth view, the true pose and its joint frames.
template <KinematicModel M>
struct TrainingExample {
  DepthView view;
  typename M::Params truth_params;
  typename M::Scalar truth_scale = 1;
  JointArray<M, SE3<typename M::Scalar>> truth;  ///< frames of truth_params at truth_scale
};

/// A training instance: an initial pose of one training image, advanced by the cascade so far.
template <KinematicModel M>
struct TrainingInstance {
  int example = 0;
  PoseCandidate<M> candidate;
};

struct CascadeOptions {
  int rounds = 3;           ///< C
  OffsetSampling sampling;  ///< offsets of the pose-indexed features (patch size)
  int threads = 0;          ///< for the instance updates (learners have their own setting)
  std::uint64_t seed = 1;
  bool quiet = true;
  std::string name = "cascade";
};

template <KinematicModel M, class Learner>
  requires learn::TrainableRegressor<Learner, PoseIndexedFeatureSpace>
class Cascade {
 public:
  struct Stage {
    int joint = 0;
    int round = 1;
    Learner model;
  };

  Cascade() = default;
  Cascade(int rounds, std::vector<Stage> stages) : rounds_(rounds), stages_(std::move(stages)) {}

  int rounds() const { return rounds_; }
  const std::vector<Stage>& stages() const { return stages_; }

  /// Runs every stage on one candidate, then refreshes all joint frames. `visited` counts forest
  /// nodes visited.
  void apply(const M& model, const DepthView& view, PoseCandidate<M>& c, std::size_t* visited = nullptr) const {
    PoseCandidate<M>* one = &c;
    apply_batch(model, view, std::span<PoseCandidate<M>* const>(&one, 1), true, visited);
  }

  /// Candidates handled together by apply_batch.
  static constexpr int kBatch = learn::kQueryBatch;

  /// apply() on several candidates, with the same results: each stage predicts for up to kBatch
  /// candidates at once (learn::predict_many), so their tree walks overlap. `include_base` false
  /// skips the base joint's stages (the tracker's propagation, whose base moves by Brownian motion).
  void apply_batch(const M& model, const DepthView& view, std::span<PoseCandidate<M>* const> candidates,
                   bool include_base, std::size_t* visited = nullptr) const {
    FeatureAnchor anchors[kBatch];
    PoseFeatureEvaluator evals[kBatch];
    float r[kBatch * 6];
    for (std::size_t first = 0; first < candidates.size(); first += kBatch) {
      const int n = static_cast<int>(std::min<std::size_t>(kBatch, candidates.size() - first));
      PoseCandidate<M>* const* cs = candidates.data() + first;
      for (const Stage& s : stages_) {
        if (s.joint == 0 && !include_base) continue;
        for (int i = 0; i < n; ++i) {
          if (s.round == 1) cs[i]->refresh(model, s.joint);
          anchors[i] = cs[i]->anchor(s.joint);
          evals[i] = PoseFeatureEvaluator{&view, &anchors[i]};
        }
        learn::predict_many(s.model, n, evals, r, visited);
        const auto dim = static_cast<std::size_t>(s.model.output_dim());
        for (int i = 0; i < n; ++i) apply_joint_update(model, *cs[i], s.joint, r + static_cast<std::size_t>(i) * dim);
      }
      for (int i = 0; i < n; ++i) cs[i]->refresh_all(model);
    }
  }

  /// Algorithm 2. `instances` hold the K initial poses of every example and are advanced in place
  /// (on return they are the cascade's outputs on the training set, useful to train the metric).
  static Cascade train(const M& model, std::span<const TrainingExample<M>> examples,
                       std::vector<TrainingInstance<M>>& instances, const CascadeOptions& options,
                       typename Learner::Params learner_params) {
    if (instances.empty()) throw std::invalid_argument(options.name + ": no training instances");
    if (options.rounds < 1) throw std::invalid_argument(options.name + ": rounds must be ≥ 1");
    for (const auto& in : instances)
      if (in.example < 0 || in.example >= static_cast<int>(examples.size()))
        throw std::invalid_argument(options.name + ": instance refers to a missing example");
    ThreadPool pool(options.threads);
    const int n = static_cast<int>(instances.size());
    PoseIndexedFeatureSpace fs(options.sampling);
    fs.reserve(instances.size());
    for (const auto& in : instances) fs.add(&examples[static_cast<std::size_t>(in.example)].view);

    std::vector<Stage> stages;
    const auto t0 = std::chrono::steady_clock::now();
    int stage_index = 0;
    for (int j = 0; j < model.num_joints(); ++j) {
      const int dim = model.dof(j).count();
      if (dim == 0) continue;
      Eigen::MatrixXf labels(dim, n);
      for (int c = 1; c <= options.rounds; ++c, ++stage_index) {
        pool.parallel_for(0, n, [&](std::ptrdiff_t i) {
          auto& in = instances[static_cast<std::size_t>(i)];
          if (c == 1) in.candidate.refresh(model, j);
          fs.anchor(static_cast<int>(i), 0) = in.candidate.anchor(j);
          joint_deviation(model, in.candidate.frames[static_cast<std::size_t>(j)],
                          examples[static_cast<std::size_t>(in.example)].truth[static_cast<std::size_t>(j)], j,
                          labels.col(i).data());
        }, 64);
        typename Learner::Params lp = learner_params;
        lp.seed = mix_seed(options.seed ^ mix_seed(static_cast<std::uint64_t>(stage_index) + 1));
        lp.name = options.name + " R_" + std::to_string(j) + "^(" + std::to_string(c) + ")";
        Learner learner = Learner::train(fs, labels, lp);
        pool.parallel_for(0, n, [&](std::ptrdiff_t i) {
          float r[6];
          auto& in = instances[static_cast<std::size_t>(i)];
          learner.predict(PoseFeatureEvaluator{&examples[static_cast<std::size_t>(in.example)].view,
                                               &fs.anchor(static_cast<int>(i), 0)}, r);
          apply_joint_update(model, in.candidate, j, r);
        }, 64);
        if (!options.quiet) {
          const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          std::fprintf(stderr, "[%s] joint %d (%s) round %d/%d: %d instances, mean |Δθ| %.4f (%.1f s)\n",
                       options.name.c_str(), j, std::string(model.name(j)).c_str(), c, options.rounds, n,
                       static_cast<double>(labels.colwise().norm().mean()), s);
        }
        stages.push_back({j, c, std::move(learner)});
      }
    }
    pool.parallel_for(0, n, [&](std::ptrdiff_t i) { instances[static_cast<std::size_t>(i)].candidate.refresh_all(model); }, 64);
    return Cascade(options.rounds, std::move(stages));
  }

 private:
  int rounds_ = 0;
  std::vector<Stage> stages_;
};

}  // namespace liex
