// PoseEstimator: depth image → preprocessing → K_t initial poses → cascade → learned metric → pose
// and predicted error (paper Algorithm 1), with the paper's two ablations as switches.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <span>
#include <memory>
#include <optional>
#include <vector>

#include "liex/estimation/head_tail_check.hpp"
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
  /// metric_consensus: the share votes for the neighbourhood to average. Two candidates are
  /// neighbours when their mean joint distance is at most this many times the skeleton's size
  /// (PoseEstimator::size_mm: the radius of gyration of its home-pose joints, times the candidate's
  /// scale); each votes with 1 / its predicted error, and the heaviest neighbourhood is averaged
  /// (PoseEstimator::consensus_members). This keeps the wrong-way-round candidates the metric ranks
  /// high out of the mean. +∞: no vote (the whole share). 1 was chosen on validation splits that do
  /// not touch the test sets (docs/pipeline-results.md, session 10).
  double consensus_radius = 1.0;
  /// Whether a head/tail check the estimator holds (set_head_tail_check) turns the metric's
  /// predictions into expected errors (expected_error_mm); false: the metric alone, as in the paper.
  bool head_tail_check = true;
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
  /// R_m's prediction for the returned pose (consensus: the averaged candidates' mean); with a head/tail
  /// check in use, the expected error it makes of it (expected_error_mm).
  float predicted_error_mm = 0;
  int chosen = -1;
  std::size_t nodes_visited = 0;
};

/// Per-thread state of PoseEstimator::estimate, reused across frames.
template <KinematicModel M>
struct EstimatorWorkspace {
  ObjectViewWorkspace view;
  std::vector<PoseCandidate<M>> candidates;
  std::vector<float> scores;
  std::vector<float> reversed;  ///< the head/tail check's P(reversed) per candidate
  std::vector<int> order;  ///< indices of the averaged candidates
  std::vector<double> distances;  ///< metric_consensus: the shortlist's pairwise distances
  std::vector<FeatureAnchor> anchors;  ///< candidates × joints
  std::vector<PoseCandidate<M>*> pointers;  ///< into candidates (the batched cascade's input)
  std::vector<std::size_t> visited;         ///< per chunk of candidates
};

template <KinematicModel M, class CascadeLearner, class MetricLearner>
class PoseEstimator {
 public:
  using CascadeT = Cascade<M, CascadeLearner>;
  using MetricT = LearnedMetric<M, MetricLearner>;
  using CheckT = HeadTailCheck<M, MetricLearner>;

  PoseEstimator(M model, CascadeT cascade, MetricT metric, EstimatorOptions options)
      : model_(std::move(model)), cascade_(std::move(cascade)), metric_(std::move(metric)), options_(options),
        pool_(std::make_shared<ThreadPool>(options.threads)), size_mm_(radius_of_gyration(model_)) {}

  const M& model() const { return model_; }
  const CascadeT& cascade() const { return cascade_; }
  const MetricT& metric() const { return metric_; }
  const EstimatorOptions& options() const { return options_; }
  /// The head/tail check R_o (beyond the paper), if the estimator has one.
  const std::optional<CheckT>& head_tail_check() const { return check_; }
  void set_head_tail_check(std::optional<CheckT> check) { check_ = std::move(check); }
  void set_options(const EstimatorOptions& o) {
    if (o.threads != options_.threads) pool_ = std::make_shared<ThreadPool>(o.threads);
    options_ = o;
  }

  /// The skeleton's size: the root-mean-square distance of its home-pose joints (scale 1) from
  /// their centroid, in mm (the unit of metric_consensus's radius).
  double size_mm() const { return size_mm_; }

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
    initial_poses(model_, view, start, k, rng, ws.candidates, options_.initial);
    ws.scores.resize(static_cast<std::size_t>(k));
    const bool check = check_.has_value() && options_.head_tail_check;
    if (check) ws.reversed.resize(static_cast<std::size_t>(k));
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
      const std::span<const PoseCandidate<M>* const> scored(cs.data(), cs.size());
      FeatureAnchor* anchors = ws.anchors.data() + static_cast<std::ptrdiff_t>(first) * joints;
      metric_.predict_batch(model_, view, scored, anchors, ws.scores.data() + first, visited);
      if (check) {
        float* p = ws.reversed.data() + first;
        check_->predict_batch(model_, view, scored, anchors, p, visited);
        for (int i = 0; i < n; ++i)
          ws.scores[static_cast<std::size_t>(first + i)] =
              expected_error_mm(ws.scores[static_cast<std::size_t>(first + i)], p[i], check_->reversed_error_mm());
      }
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
    // The candidates whose joint positions are averaged: all (in index order), the consensus set,
    // or the pick alone.
    ws.order.resize(static_cast<std::size_t>(k));
    int n = 1;
    ws.order[0] = best;
    if (options_.selection == CandidateSelection::average && k > 1) {
      std::iota(ws.order.begin(), ws.order.end(), 0);
      n = k;
    } else if (options_.selection == CandidateSelection::metric_consensus && k > 1) {
      n = consensus_members(ws, k);
      double predicted = 0;
      for (int i = 0; i < n; ++i) predicted += ws.scores[static_cast<std::size_t>(ws.order[static_cast<std::size_t>(i)])];
      r.predicted_error_mm = static_cast<float>(predicted / n);
    }
    for (int i = 0; i < n; ++i) {
      const auto& c = ws.candidates[static_cast<std::size_t>(ws.order[static_cast<std::size_t>(i)])];
      for (int j = 0; j < joints; ++j) r.positions[static_cast<std::size_t>(j)] += c.position(j);
    }
    if (n > 1)
      for (auto& p : r.positions) p /= static_cast<typename M::Scalar>(n);
    return r;
  }

  /// The candidates and their predicted errors of the last call on `ws` (for the candidate figures).
  static const std::vector<PoseCandidate<M>>& candidates(const EstimatorWorkspace<M>& ws) { return ws.candidates; }

 private:
  /// metric_consensus: writes the members to ws.order[0..m) and returns m.
  ///  1. The shortlist: the round(fraction·k) candidates of lowest predicted error (at least one;
  ///     ties and NaN scores, ranked last, broken by index, so it does not depend on the partition's
  ///     internal order). With an infinite radius the members are the shortlist.
  ///  2. Otherwise the shortlist votes: candidate a's neighbourhood is the shortlisted candidates
  ///     within radius·size·scale_a of it (mean joint distance); its weight is the sum of 1 / predicted
  ///     error over the neighbourhood. The members are the heaviest neighbourhood (ties: the anchor
  ///     of lower predicted error, then lower index). A few confident candidates that agree outvote a
  ///     wrong-way-round one the metric happens to rank first, and far-off ones drop out of the mean.
  int consensus_members(EstimatorWorkspace<M>& ws, int k) const {
    const int n = std::clamp(static_cast<int>(std::lround(options_.consensus_fraction * k)), 1, k);
    std::iota(ws.order.begin(), ws.order.end(), 0);
    const auto& sc = ws.scores;
    const auto ranks_before = [&sc](int a, int b) {
      const float x = sc[static_cast<std::size_t>(a)], y = sc[static_cast<std::size_t>(b)];
      const bool xn = std::isnan(x), yn = std::isnan(y);
      if (xn != yn) return yn;
      if (!xn && x != y) return x < y;
      return a < b;
    };
    std::nth_element(ws.order.begin(), ws.order.begin() + (n - 1), ws.order.end(), ranks_before);
    if (!(options_.consensus_radius < std::numeric_limits<double>::infinity()) || n == 1) return n;
    // Pairwise mean joint distances within the shortlist (n × n, symmetric).
    const int joints = model_.num_joints();
    const auto un = static_cast<std::size_t>(n);
    ws.distances.resize(un * un);
    for (std::size_t a = 0; a < un; ++a) {
      ws.distances[a * un + a] = 0;
      const auto& ca = ws.candidates[static_cast<std::size_t>(ws.order[a])];
      for (std::size_t b = a + 1; b < un; ++b) {
        const auto& cb = ws.candidates[static_cast<std::size_t>(ws.order[b])];
        double sum = 0;
        for (int j = 0; j < joints; ++j) sum += static_cast<double>((ca.position(j) - cb.position(j)).norm());
        ws.distances[a * un + b] = ws.distances[b * un + a] = sum / joints;
      }
    }
    const auto limit = [&](std::size_t a) {
      return options_.consensus_radius * size_mm_ *
             static_cast<double>(ws.candidates[static_cast<std::size_t>(ws.order[a])].scale);
    };
    std::size_t anchor = 0;
    double heaviest = -1;
    for (std::size_t a = 0; a < un; ++a) {
      double weight = 0;
      const double la = limit(a);
      for (std::size_t b = 0; b < un; ++b) {
        const float s = sc[static_cast<std::size_t>(ws.order[b])];
        if (ws.distances[a * un + b] <= la && !std::isnan(s)) weight += 1.0 / std::max(1e-3, static_cast<double>(s));
      }
      if (weight > heaviest || (weight == heaviest && ranks_before(ws.order[a], ws.order[anchor]))) {
        heaviest = weight;
        anchor = a;
      }
    }
    // The members, compacted in shortlist order (kept ≤ b); the anchor always is one (even when
    // its limit is NaN).
    const double la = limit(anchor);
    std::size_t kept = 0;
    for (std::size_t b = 0; b < un; ++b)
      if (b == anchor || ws.distances[anchor * un + b] <= la) ws.order[kept++] = ws.order[b];
    return static_cast<int>(kept);
  }

  static double radius_of_gyration(const M& model) {
    // Home joint positions at scale 1: the offsets summed along each chain (parents come first).
    const int joints = model.num_joints();
    std::vector<Eigen::Vector3d> home(static_cast<std::size_t>(joints));
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int j = 0; j < joints; ++j) {
      const int p = model.parent(j);
      const Eigen::Vector3d offset = model.offset(j).template cast<double>();
      home[static_cast<std::size_t>(j)] = p < 0 ? offset : Eigen::Vector3d(home[static_cast<std::size_t>(p)] + offset);
      centre += home[static_cast<std::size_t>(j)];
    }
    centre /= static_cast<double>(joints);
    double sum = 0;
    for (const auto& x : home) sum += (x - centre).squaredNorm();
    return std::sqrt(sum / static_cast<double>(joints));
  }

  M model_;
  CascadeT cascade_;
  MetricT metric_;
  std::optional<CheckT> check_;
  EstimatorOptions options_;
  std::shared_ptr<ThreadPool> pool_;
  double size_mm_ = 0;
};

}  // namespace liex
