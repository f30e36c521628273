// Random forests for regression (the cascade's R_j^(c) and the metric R_m) and classification (the
// action classifier R_a), trained breadth-first over any FeatureSpace.
//
// Determinism: tree t draws all its randomness (bootstrap, candidate features, thresholds) from
// make_stream(seed, t); nodes are trained in parallel over candidate features with index-ordered
// reductions. The model is therefore byte-identical for 1, 2 or any number of threads.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "liex/learn/tree_training.hpp"

namespace liex::learn {

struct ForestParams {
  int trees = 10;
  TreeParams tree;
  bool bagging = true;         ///< bootstrap sample (with replacement) per tree
  double bag_fraction = 1.0;   ///< bootstrap size as a fraction of the training set
  int threads = 0;             ///< 0 = all hardware threads
  std::uint64_t seed = 1;
  bool quiet = true;           ///< false: one progress line per tree on stderr
  std::string name = "forest"; ///< used in progress lines
};

namespace forest_detail {

inline std::vector<int> bootstrap(int n, const ForestParams& p, Rng& rng) {
  std::vector<int> idx;
  if (!p.bagging) {
    idx.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) idx[static_cast<std::size_t>(i)] = i;
    return idx;
  }
  const int size = std::max(1, static_cast<int>(std::lround(p.bag_fraction * n)));
  idx.resize(static_cast<std::size_t>(size));
  for (auto& i : idx) i = static_cast<int>(uniform_index(rng, static_cast<std::uint64_t>(n)));
  std::sort(idx.begin(), idx.end());  // memory-friendly order; deterministic
  return idx;
}

template <FeatureSpace FS, class Target>
FlatForest<typename FS::Feature> train_forest(const FS& fs, const Target& target, const ForestParams& p) {
  const int n = fs.num_samples();
  if (n <= 0) throw std::invalid_argument(p.name + ": no training samples");
  if (p.trees <= 0) throw std::invalid_argument(p.name + ": the number of trees must be positive");
  ThreadPool pool(p.threads);
  FlatForest<typename FS::Feature> forest(target.leaf_size());
  const auto t0 = std::chrono::steady_clock::now();
  for (int t = 0; t < p.trees; ++t) {
    Rng rng = make_stream(p.seed, static_cast<std::uint64_t>(t));
    std::vector<int> idx = bootstrap(n, p, rng);
    const auto tree = train_tree(fs, target, idx, p.tree, rng, pool);
    forest.append_tree(tree.nodes, tree.leaves);
    if (!p.quiet) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::fprintf(stderr, "[%s] tree %d/%d: %zu nodes, depth %d, %d samples (%.1f s)\n", p.name.c_str(), t + 1,
                   p.trees, tree.nodes.size(), tree.depth, n, s);
    }
  }
  return forest;
}

}  // namespace forest_detail

/// Regression forest: predicts the mean over trees of the leaves' modes.
template <class FeatureT>
class RandomForestRegressor {
 public:
  using Feature = FeatureT;
  using Params = ForestParams;

  RandomForestRegressor() = default;
  explicit RandomForestRegressor(FlatForest<Feature> forest) : forest_(std::move(forest)) {}

  /// `labels` is output_dim × N, column i the target of sample i.
  template <FeatureSpace FS>
    requires std::same_as<typename FS::Feature, Feature>
  static RandomForestRegressor train(const FS& fs, const Eigen::MatrixXf& labels, const Params& p) {
    if (labels.cols() != fs.num_samples())
      throw std::invalid_argument(p.name + ": " + std::to_string(labels.cols()) + " labels for " +
                                  std::to_string(fs.num_samples()) + " samples");
    if (labels.rows() == 0) throw std::invalid_argument(p.name + ": zero-dimensional labels");
    if (!labels.allFinite()) throw std::invalid_argument(p.name + ": labels contain NaN or infinity");
    return RandomForestRegressor(forest_detail::train_forest(fs, RegressionTarget{&labels}, p));
  }

  int output_dim() const { return forest_.leaf_size(); }
  template <class Eval>
  void predict(Eval&& eval, float* out, std::size_t* visited = nullptr) const {
    forest_.predict_mean(eval, out, visited);
  }
  /// predict for `n` queries at once (query q: evals[q], outputs at out + q·output_dim()); the same
  /// values as n predict calls, with the trees of all queries walked in lockstep (tree.hpp).
  template <class Eval>
  void predict_batch(int n, const Eval* evals, float* out, std::size_t* visited = nullptr) const {
    forest_.predict_mean_batch(n, evals, out, visited);
  }
  const FlatForest<Feature>& forest() const { return forest_; }

 private:
  FlatForest<Feature> forest_;
};

/// Classification forest: predicts the average of the leaves' class distributions.
template <class FeatureT>
class RandomForestClassifier {
 public:
  using Feature = FeatureT;
  using Params = ForestParams;

  RandomForestClassifier() = default;
  explicit RandomForestClassifier(FlatForest<Feature> forest) : forest_(std::move(forest)) {}

  /// `labels[i]` ∈ [0, classes) is the class of sample i.
  template <FeatureSpace FS>
    requires std::same_as<typename FS::Feature, Feature>
  static RandomForestClassifier train(const FS& fs, const std::vector<int>& labels, int classes, const Params& p) {
    if (static_cast<int>(labels.size()) != fs.num_samples())
      throw std::invalid_argument(p.name + ": " + std::to_string(labels.size()) + " labels for " +
                                  std::to_string(fs.num_samples()) + " samples");
    if (classes < 2) throw std::invalid_argument(p.name + ": need at least two classes");
    for (int l : labels)
      if (l < 0 || l >= classes)
        throw std::invalid_argument(p.name + ": label " + std::to_string(l) + " outside 0.." + std::to_string(classes - 1));
    return RandomForestClassifier(forest_detail::train_forest(fs, ClassificationTarget{&labels, classes}, p));
  }

  int num_classes() const { return forest_.leaf_size(); }
  template <class Eval>
  void predict_proba(Eval&& eval, float* out, std::size_t* visited = nullptr) const {
    forest_.predict_mean(eval, out, visited);
  }
  template <class Eval>
  int predict(Eval&& eval) const {
    std::vector<float> p(static_cast<std::size_t>(num_classes()));
    predict_proba(eval, p.data());
    return static_cast<int>(std::max_element(p.begin(), p.end()) - p.begin());
  }
  const FlatForest<Feature>& forest() const { return forest_; }

 private:
  FlatForest<Feature> forest_;
};

}  // namespace liex::learn
