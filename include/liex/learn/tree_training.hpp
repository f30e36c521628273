// Breadth-first training of one decision tree over a feature space (SPEC §4).
//
// At each node: draw m candidate features and, per feature, |Λ| thresholds uniformly over the
// node's value range; keep the (feature, threshold) of largest gain; stop at depth L or below l_n
// samples. Candidates are evaluated in parallel chunks, but every random number is drawn in a fixed
// order from the tree's own stream and ties are broken by candidate index, so the tree is identical
// for any thread count.
//
// Within a chunk the candidates are evaluated a block at a time, sample by sample: all of a block's
// tests read one sample's image one after the other while it is in cache (candidate by candidate,
// every read would land in another training image). The values, and so the tree, are those of the
// candidate-by-candidate order.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "liex/learn/concepts.hpp"
#include "liex/learn/mean_shift.hpp"
#include "liex/learn/tree.hpp"
#include "liex/util/random.hpp"
#include "liex/util/thread_pool.hpp"

namespace liex::learn {

enum class LeafMode : std::uint8_t { mean = 0, mean_shift = 1 };

struct TreeParams {
  int max_depth = 20;             ///< L (the root has depth 0)
  int min_samples = 5;            ///< l_n: nodes with fewer samples become leaves
  int candidate_features = 500;   ///< m
  int candidate_thresholds = 16;  ///< |Λ| per candidate feature
  LeafMode leaf_mode = LeafMode::mean_shift;
  float bandwidth = 0.0f;         ///< mean-shift σ (label units); ≤ 0: Silverman's rule per leaf
};

/// Regression target: labels are the columns of a D × N matrix; the gain is the reduction of the
/// summed squared distance of the labels to their mean (trace of the covariance), and leaves hold the
/// mean-shift mode (or the mean) of their labels.
struct RegressionTarget {
  const Eigen::MatrixXf* labels = nullptr;
  int stride() const { return 1 + static_cast<int>(labels->rows()); }  // [count, Σy]
  int leaf_size() const { return static_cast<int>(labels->rows()); }
  void add(double* stats, int sample) const {
    stats[0] += 1.0;
    const auto y = labels->col(sample);
    for (Eigen::Index d = 0; d < y.size(); ++d) stats[1 + d] += y(d);
  }
  /// n·gain = ‖Σ_l‖²/n_l + ‖Σ_r‖²/n_r − ‖Σ‖²/n (the Σ‖y‖² terms cancel).
  double gain(const double* left, const double* total) const {
    const double nl = left[0], n = total[0], nr = n - nl;
    if (nl < 1 || nr < 1) return -1.0;
    double sl = 0, sr = 0, st = 0;
    for (int d = 1; d < stride(); ++d) {
      const double r = total[d] - left[d];
      sl += left[d] * left[d];
      sr += r * r;
      st += total[d] * total[d];
    }
    return (sl / nl + sr / nr - st / n) / n;
  }
  void leaf(std::span<const int> samples, const TreeParams& p, float* out) const {
    Eigen::MatrixXf pts(labels->rows(), static_cast<Eigen::Index>(samples.size()));
    for (std::size_t i = 0; i < samples.size(); ++i) pts.col(static_cast<Eigen::Index>(i)) = labels->col(samples[i]);
    Eigen::VectorXf v;
    if (p.leaf_mode == LeafMode::mean_shift) {
      MeanShiftOptions o;
      o.bandwidth = p.bandwidth;
      v = mean_shift_mode(pts, o);
    } else {
      v = samples.empty() ? Eigen::VectorXf::Zero(labels->rows()) : Eigen::VectorXf(pts.rowwise().mean());
    }
    for (Eigen::Index d = 0; d < v.size(); ++d) out[d] = v(d);
  }
};

/// Classification target: integer labels in [0, K); Shannon information gain; leaves hold the class
/// distribution (normalised histogram).
struct ClassificationTarget {
  const std::vector<int>* labels = nullptr;
  int classes = 0;
  int stride() const { return 1 + classes; }  // [count, per-class counts]
  int leaf_size() const { return classes; }
  void add(double* stats, int sample) const {
    stats[0] += 1.0;
    stats[1 + (*labels)[static_cast<std::size_t>(sample)]] += 1.0;
  }
  static double entropy_term(double c, double n) { return c > 0 ? -c / n * std::log(c / n) : 0.0; }
  double gain(const double* left, const double* total) const {
    const double nl = left[0], n = total[0], nr = n - nl;
    if (nl < 1 || nr < 1) return -1.0;
    double h = 0, hl = 0, hr = 0;
    for (int k = 1; k <= classes; ++k) {
      h += entropy_term(total[k], n);
      hl += entropy_term(left[k], nl);
      hr += entropy_term(total[k] - left[k], nr);
    }
    return h - (nl / n) * hl - (nr / n) * hr;
  }
  void leaf(std::span<const int> samples, const TreeParams&, float* out) const {
    for (int k = 0; k < classes; ++k) out[k] = 0.0f;
    for (int s : samples) out[(*labels)[static_cast<std::size_t>(s)]] += 1.0f;
    const float inv = samples.empty() ? 0.0f : 1.0f / static_cast<float>(samples.size());
    for (int k = 0; k < classes; ++k) out[k] *= inv;
  }
};

/// One trained tree in local numbering, with its training statistics.
template <class Feature>
struct TrainedTree {
  std::vector<TreeNode<Feature>> nodes;
  std::vector<float> leaves;
  int depth = 0;
};

/// Trains one tree on the samples `indices` (which it reorders) with the tree's own RNG stream.
template <FeatureSpace FS, class Target>
TrainedTree<typename FS::Feature> train_tree(const FS& fs, const Target& target, std::vector<int>& indices,
                                             const TreeParams& p, Rng& rng, ThreadPool& pool) {
  using Feature = typename FS::Feature;
  TrainedTree<Feature> tree;
  const int stride = target.stride();
  const int m = std::max(1, p.candidate_features);
  const int nt = std::max(1, p.candidate_thresholds);
  const int max_n = static_cast<int>(indices.size());
  const int chunks = std::max(1, std::min(m, pool.size() * 4));
  // Candidates per evaluation block: up to 64, fewer for large nodes (≤ 2^20 values per chunk).
  const int block = std::clamp((1 << 20) / std::max(1, max_n), 1, 64);

  // Per-chunk scratch, allocated once per tree.
  struct Scratch {
    std::vector<float> values;  // block × n: candidate q's value of sample i at [q·n + i]
    std::vector<double> bins;
    std::vector<float> thresholds;
  };
  std::vector<Scratch> scratch(static_cast<std::size_t>(chunks));
  for (auto& s : scratch) {
    s.values.resize(static_cast<std::size_t>(max_n) * static_cast<std::size_t>(block));
    s.bins.resize(static_cast<std::size_t>((nt + 1) * stride));
    s.thresholds.resize(static_cast<std::size_t>(nt));
  }
  std::vector<Feature> features(static_cast<std::size_t>(m));
  std::vector<float> uniforms(static_cast<std::size_t>(m) * static_cast<std::size_t>(nt));
  struct Best {
    double gain = 0.0;
    int candidate = -1;
    float threshold = 0.0f;
  };
  std::vector<Best> chunk_best(static_cast<std::size_t>(chunks));
  std::vector<double> total(static_cast<std::size_t>(stride));
  std::vector<int> right_buffer(static_cast<std::size_t>(max_n));

  struct Pending {
    std::int32_t node;
    int begin, end, depth;
  };
  std::deque<Pending> queue;
  tree.nodes.emplace_back();
  queue.push_back({0, 0, max_n, 0});
  const int leaf_size = target.leaf_size();

  auto make_leaf = [&](const Pending& job) {
    const auto leaf_index = static_cast<std::int32_t>(tree.leaves.size() / static_cast<std::size_t>(leaf_size));
    tree.leaves.resize(tree.leaves.size() + static_cast<std::size_t>(leaf_size));
    target.leaf(std::span<const int>(indices.data() + job.begin, static_cast<std::size_t>(job.end - job.begin)), p,
                tree.leaves.data() + static_cast<std::size_t>(leaf_index) * static_cast<std::size_t>(leaf_size));
    tree.nodes[static_cast<std::size_t>(job.node)].child = -(leaf_index + 1);
  };

  while (!queue.empty()) {
    const Pending job = queue.front();
    queue.pop_front();
    tree.depth = std::max(tree.depth, job.depth);
    const int n = job.end - job.begin;
    if (job.depth >= p.max_depth || n < std::max(2, p.min_samples)) {
      make_leaf(job);
      continue;
    }
    std::fill(total.begin(), total.end(), 0.0);
    for (int i = job.begin; i < job.end; ++i) target.add(total.data(), indices[static_cast<std::size_t>(i)]);
    // All random draws for this node, in a fixed order, before any parallel work.
    for (auto& f : features) f = fs.sample_feature(rng);
    for (auto& u : uniforms) u = static_cast<float>(uniform01(rng));

    const int per_chunk = (m + chunks - 1) / chunks;
    pool.parallel_for(0, chunks, [&](std::ptrdiff_t c) {
      Scratch& s = scratch[static_cast<std::size_t>(c)];
      Best best;
      const int c0 = static_cast<int>(c) * per_chunk, c1 = std::min(m, c0 + per_chunk);
      for (int b0 = c0; b0 < c1; b0 += block) {
        const int b1 = std::min(c1, b0 + block);
        for (int i = 0; i < n; ++i) {
          const int smp = indices[static_cast<std::size_t>(job.begin + i)];
          for (int cand = b0; cand < b1; ++cand)
            s.values[static_cast<std::size_t>(cand - b0) * static_cast<std::size_t>(n) + static_cast<std::size_t>(i)] =
                static_cast<float>(fs.evaluate(features[static_cast<std::size_t>(cand)], smp));
        }
        for (int cand = b0; cand < b1; ++cand) {
          const float* values = s.values.data() + static_cast<std::size_t>(cand - b0) * static_cast<std::size_t>(n);
          float lo = std::numeric_limits<float>::infinity(), hi = -lo;
          for (int i = 0; i < n; ++i) {
            lo = std::min(lo, values[i]);
            hi = std::max(hi, values[i]);
          }
          if (!(hi > lo)) continue;  // constant (or NaN) feature: no split
          for (int k = 0; k < nt; ++k)
            s.thresholds[static_cast<std::size_t>(k)] =
                lo + uniforms[static_cast<std::size_t>(cand) * static_cast<std::size_t>(nt) + static_cast<std::size_t>(k)] * (hi - lo);
          std::sort(s.thresholds.begin(), s.thresholds.end());
          // bins[b] collects samples with exactly b thresholds below their value; the left set of
          // threshold k (φ > t_k) is the union of bins k+1 … nt.
          std::fill(s.bins.begin(), s.bins.end(), 0.0);
          // A sample's bin is the number of thresholds below its value (std::lower_bound's index,
          // counted without branches: which side of a threshold a value falls is unpredictable).
          const float* t = s.thresholds.data();
          for (int i = 0; i < n; ++i) {
            const float v = values[i];
            int b = 0;
            for (int k = 0; k < nt; ++k) b += static_cast<int>(t[k] < v);
            target.add(s.bins.data() + b * stride, indices[static_cast<std::size_t>(job.begin + i)]);
          }
          // Suffix sums: after this, bins[b] holds the statistics of all samples in bins ≥ b.
          for (int b = nt - 1; b >= 0; --b)
            for (int d = 0; d < stride; ++d)
              s.bins[static_cast<std::size_t>(b * stride + d)] += s.bins[static_cast<std::size_t>((b + 1) * stride + d)];
          for (int k = 0; k < nt; ++k) {
            const double g = target.gain(s.bins.data() + (k + 1) * stride, total.data());
            if (g > best.gain) best = {g, cand, s.thresholds[static_cast<std::size_t>(k)]};
          }
        }
      }
      chunk_best[static_cast<std::size_t>(c)] = best;
    });
    Best best;
    for (const auto& b : chunk_best)  // chunks in candidate order: ties keep the lowest candidate
      if (b.candidate >= 0 && b.gain > best.gain) best = b;
    if (best.candidate < 0 || !(best.gain > 1e-12)) {
      make_leaf(job);
      continue;
    }
    const Feature& f = features[static_cast<std::size_t>(best.candidate)];
    // Stable partition: left (φ > ε) first, keeping sample order so training is reproducible.
    int n_left = 0, n_right = 0;
    for (int i = job.begin; i < job.end; ++i) {
      const int smp = indices[static_cast<std::size_t>(i)];
      if (static_cast<float>(fs.evaluate(f, smp)) > best.threshold)
        indices[static_cast<std::size_t>(job.begin + n_left++)] = smp;
      else
        right_buffer[static_cast<std::size_t>(n_right++)] = smp;
    }
    std::copy(right_buffer.begin(), right_buffer.begin() + n_right, indices.begin() + job.begin + n_left);
    const auto left_child = static_cast<std::int32_t>(tree.nodes.size());
    {
      auto& node = tree.nodes[static_cast<std::size_t>(job.node)];
      node.feature = f;
      node.threshold = best.threshold;
      node.child = left_child;
    }
    tree.nodes.emplace_back();
    tree.nodes.emplace_back();
    queue.push_back({left_child, job.begin, job.begin + n_left, job.depth + 1});
    queue.push_back({left_child + 1, job.begin + n_left, job.end, job.depth + 1});
  }
  return tree;
}

}  // namespace liex::learn
