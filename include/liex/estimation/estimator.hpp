// PoseEstimator: depth image → preprocessing → K_t initial poses → cascade → learned metric → pose
// and predicted error (paper Algorithm 1), with the paper's two ablations as switches.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <span>
#include <memory>
#include <vector>

#include "liex/estimation/initial_poses.hpp"
#include "liex/estimation/metric.hpp"
#include "liex/estimation/object_view.hpp"

namespace liex {

enum class CandidateSelection {
  learned_metric,    ///< Lie-X: the candidate of lowest predicted error
  average,           ///< ablation "w/o learned metric": joint-wise 3D mean of the candidates
  metric_consensus,  ///< beyond the paper: joint-wise 3D mean of the candidates the metric ranks best
};

struct EstimatorOptions {
  int candidates = 40;  ///< K_t (1 = the ablation "w/o multiple initial poses")
  CandidateSelection selection = CandidateSelection::learned_metric;
  /// metric_consensus: the share of the K_t candidates (those of lowest predicted error, at least
  /// one) whose joint positions are averaged. The metric rejects the wrong-way-round and stuck
  /// candidates; the mean of the survivors cancels their independent per-candidate noise, which a
  /// single pick keeps.
  double consensus_fraction = 0.25;
  InitialPoseOptions initial;
  ObjectViewOptions view;
  int threads = 1;  ///< > 1: candidates in parallel
};

template <KinematicModel M>
struct EstimateResult {
  using Scalar = typename M::Scalar;
  JointArray<M, typename M::Vector3> positions;  ///< camera frame, mm
  typename M::Params params;                     ///< the best-scored candidate's (not the averaged pose's)
  Scalar scale = 1;
  float predicted_error_mm = 0;                  ///< R_m's prediction for the returned pose (consensus: the averaged candidates' mean)
  int chosen = -1;
  std::size_t nodes_visited = 0;
};

/// Per-thread state of PoseEstimator::estimate, reused across frames.
template <KinematicModel M>
struct EstimatorWorkspace {
  ObjectViewWorkspace view;
  std::vector<PoseCandidate<M>> candidates;
  std::vector<float> scores;
  std::vector<int> order;  ///< candidate indices (metric_consensus)
  std::vector<FeatureAnchor> anchors;  ///< candidates × joints
  std::vector<PoseCandidate<M>*> pointers;  ///< into candidates (the batched cascade's input)
  std::vector<std::size_t> visited;         ///< per chunk of candidates
};

template <KinematicModel M, class CascadeLearner, class MetricLearner>
class PoseEstimator {
 public:
  using CascadeT = Cascade<M, CascadeLearner>;
  using MetricT = LearnedMetric<M, MetricLearner>;

  PoseEstimator(M model, CascadeT cascade, MetricT metric, EstimatorOptions options)
      : model_(std::move(model)), cascade_(std::move(cascade)), metric_(std::move(metric)), options_(options),
        pool_(std::make_shared<ThreadPool>(options.threads)) {}

  const M& model() const { return model_; }
  const CascadeT& cascade() const { return cascade_; }
  const MetricT& metric() const { return metric_; }
  const EstimatorOptions& options() const { return options_; }
  void set_options(const EstimatorOptions& o) {
    if (o.threads != options_.threads) pool_ = std::make_shared<ThreadPool>(o.threads);
    options_ = o;
  }

  /// Estimates the pose in `depth`. The initial poses are drawn from `rng`. Throws NoForegroundError
  /// for frames without an object.
  template <class S>
  EstimateResult<M> estimate(const DepthImage& depth, const PinholeCamera<S>& camera, Rng& rng,
                             EstimatorWorkspace<M>& ws) const {
    Eigen::Vector3d start;
    const DepthView view = make_object_view(depth, camera, options_.view, ws.view, start);
    return estimate_view(view, start.cast<typename M::Scalar>(), rng, ws);
  }

  /// The same on an already extracted object view and start point.
  EstimateResult<M> estimate_view(const DepthView& view, const typename M::Vector3& start, Rng& rng,
                                  EstimatorWorkspace<M>& ws) const {
    return estimate_view(view, start, rng, ws, options_.candidates);
  }

  /// The same with `candidates` initial poses instead of the options' K_t.
  EstimateResult<M> estimate_view(const DepthView& view, const typename M::Vector3& start, Rng& rng,
                                  EstimatorWorkspace<M>& ws, int candidates) const {
    const int k = std::max(1, candidates);
    const int joints = model_.num_joints();
    initial_poses(model_, start, k, rng, ws.candidates, options_.initial);
    ws.scores.resize(static_cast<std::size_t>(k));
    ws.anchors.resize(static_cast<std::size_t>(k) * static_cast<std::size_t>(joints));
    // Candidates are processed in chunks (at most the cascade's batch, and at least one chunk per
    // thread) whose tree walks overlap; each candidate's result is independent of the chunking.
    const int threads = std::max(1, options_.threads);
    int chunks = std::max(threads, (k + CascadeT::kBatch - 1) / CascadeT::kBatch);
    chunks = std::min(k, (chunks + threads - 1) / threads * threads);
    const int per = (k + chunks - 1) / chunks;
    ws.pointers.resize(static_cast<std::size_t>(k));
    for (int i = 0; i < k; ++i) ws.pointers[static_cast<std::size_t>(i)] = &ws.candidates[static_cast<std::size_t>(i)];
    ws.visited.assign(static_cast<std::size_t>(chunks), 0);
    const auto run = [&](std::ptrdiff_t chunk) {
      const int first = static_cast<int>(chunk) * per, n = std::min(per, k - first);
      if (n <= 0) return;
      auto* visited = &ws.visited[static_cast<std::size_t>(chunk)];
      const std::span<PoseCandidate<M>* const> cs(ws.pointers.data() + first, static_cast<std::size_t>(n));
      cascade_.apply_batch(model_, view, cs, true, visited);
      metric_.predict_batch(model_, view, std::span<const PoseCandidate<M>* const>(cs.data(), cs.size()),
                            ws.anchors.data() + static_cast<std::ptrdiff_t>(first) * joints,
                            ws.scores.data() + first, visited);
    };
    if (options_.threads > 1) {
      pool_->parallel_for(0, chunks, run, 1);
    } else {
      for (int c = 0; c < chunks; ++c) run(c);
    }
    EstimateResult<M> r;
    r.positions = make_joint_array<typename M::Vector3>(model_, M::Vector3::Zero());
    for (auto v : ws.visited) r.nodes_visited += v;
    int best = 0;
    for (int i = 1; i < k; ++i)
      if (ws.scores[static_cast<std::size_t>(i)] < ws.scores[static_cast<std::size_t>(best)]) best = i;
    r.chosen = best;
    const auto& chosen = ws.candidates[static_cast<std::size_t>(best)];
    r.params = chosen.params;
    r.scale = chosen.scale;
    r.predicted_error_mm = ws.scores[static_cast<std::size_t>(best)];
    if (options_.selection == CandidateSelection::average && k > 1) {
      for (const auto& c : ws.candidates)
        for (int j = 0; j < joints; ++j) r.positions[static_cast<std::size_t>(j)] += c.position(j);
      for (auto& p : r.positions) p /= static_cast<typename M::Scalar>(k);
    } else if (options_.selection == CandidateSelection::metric_consensus && k > 1) {
      const int n = std::clamp(static_cast<int>(std::lround(options_.consensus_fraction * k)), 1, k);
      // The n lowest predicted errors; ties (and NaN scores, ranked last) are broken by index, so
      // the chosen set does not depend on the partition's internal order.
      ws.order.resize(static_cast<std::size_t>(k));
      std::iota(ws.order.begin(), ws.order.end(), 0);
      const auto& sc = ws.scores;
      std::nth_element(ws.order.begin(), ws.order.begin() + (n - 1), ws.order.end(), [&sc](int a, int b) {
        const float x = sc[static_cast<std::size_t>(a)], y = sc[static_cast<std::size_t>(b)];
        const bool xn = std::isnan(x), yn = std::isnan(y);
        if (xn != yn) return yn;
        if (!xn && x != y) return x < y;
        return a < b;
      });
      double predicted = 0;
      for (int i = 0; i < n; ++i) {
        const int c = ws.order[static_cast<std::size_t>(i)];
        for (int j = 0; j < joints; ++j)
          r.positions[static_cast<std::size_t>(j)] += ws.candidates[static_cast<std::size_t>(c)].position(j);
        predicted += ws.scores[static_cast<std::size_t>(c)];
      }
      for (auto& p : r.positions) p /= static_cast<typename M::Scalar>(n);
      r.predicted_error_mm = static_cast<float>(predicted / n);
    } else {
      for (int j = 0; j < joints; ++j) r.positions[static_cast<std::size_t>(j)] = chosen.position(j);
    }
    return r;
  }

  /// The candidates and their predicted errors of the last call on `ws` (for the candidate figures).
  static const std::vector<PoseCandidate<M>>& candidates(const EstimatorWorkspace<M>& ws) { return ws.candidates; }

 private:
  M model_;
  CascadeT cascade_;
  MetricT metric_;
  EstimatorOptions options_;
  std::shared_ptr<ThreadPool> pool_;
};

}  // namespace liex
