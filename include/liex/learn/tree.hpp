// Flat storage of a forest of binary decision trees and its traversal.
//
// All trees' nodes live in one array; each tree's nodes are in breadth-first order, so a split
// node's children are adjacent (left = child, right = child + 1). Leaves index a flat array of
// `leaf_size` floats each (a regression output or a class distribution).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace liex::learn {

template <class Feature>
struct TreeNode {
  Feature feature{};
  float threshold = 0.0f;
  /// ≥ 0: index of the left child (right child = child + 1); < 0: leaf number −(child + 1).
  std::int32_t child = -1;

  bool is_leaf() const { return child < 0; }
  std::int32_t leaf() const { return -(child + 1); }
};

template <class Feature>
class FlatForest {
 public:
  using Node = TreeNode<Feature>;

  FlatForest() = default;
  explicit FlatForest(int leaf_size) : leaf_size_(leaf_size) {}

  int num_trees() const { return static_cast<int>(roots_.size()); }
  int leaf_size() const { return leaf_size_; }
  std::size_t num_nodes() const { return nodes_.size(); }
  std::size_t num_leaves() const { return leaf_size_ > 0 ? leaves_.size() / static_cast<std::size_t>(leaf_size_) : 0; }

  /// The leaf values reached in tree t by the query; a binary test sends a sample left when
  /// φ > ε (SPEC §4). `visited`, when given, is incremented by the number of nodes visited.
  template <class Eval>
  const float* leaf_for(int t, Eval&& eval, std::size_t* visited = nullptr) const {
    std::int32_t n = roots_[static_cast<std::size_t>(t)];
    std::size_t steps = 1;
    for (;;) {
      const Node& node = nodes_[static_cast<std::size_t>(n)];
      if (node.child < 0) {
        if (visited) *visited += steps;
        return leaves_.data() + static_cast<std::size_t>(node.leaf()) * static_cast<std::size_t>(leaf_size_);
      }
      n = static_cast<float>(eval(node.feature)) > node.threshold ? node.child : node.child + 1;
      ++steps;
    }
  }

  /// Mean of the trees' leaf values (see predict_mean_batch for how the trees are walked).
  template <class Eval>
  void predict_mean(Eval&& eval, float* out, std::size_t* visited = nullptr) const {
    walk_lockstep(1, [&](int, const Feature& f) { return eval(f); }, out, visited);
  }

  /// predict_mean for `n` queries at once: query q is evaluated by evals[q] and writes its
  /// leaf_size() outputs at out + q·leaf_size(). All (tree, query) walks are made in lockstep, up
  /// to kLockstep at a time: each round takes one step down every unfinished walk, so the node loads
  /// of different walks (cache misses in a large forest) are independent and overlap instead of
  /// forming one long chain of dependent loads. Each query's leaves are summed in tree order, so the
  /// result is bit-identical to walking the trees one by one.
  template <class Eval>
  void predict_mean_batch(int n, const Eval* evals, float* out, std::size_t* visited = nullptr) const {
    walk_lockstep(n, [&](int q, const Feature& f) { return evals[q](f); }, out, visited);
  }

  /// Walks processed together.
  static constexpr int kLockstep = 32;

 private:
  // Asks for node n's cache lines ahead of its visit in the next round: the feature tests'
  // data-dependent branches mispredict often, and each misprediction would cancel the loads the
  // processor had started on its own.
  void prefetch(std::int32_t n) const {
#if defined(__GNUC__)
    const char* p = reinterpret_cast<const char*>(nodes_.data() + n);
    __builtin_prefetch(p);
    __builtin_prefetch(p + sizeof(Node) - 1);
#else
    (void)n;
#endif
  }

  template <class EvalAt>
  void walk_lockstep(int queries, EvalAt&& eval_at, float* out, std::size_t* visited) const {
    const auto ls = static_cast<std::size_t>(leaf_size_);
    for (std::size_t k = 0; k < static_cast<std::size_t>(queries) * ls; ++k) out[k] = 0.0f;
    const int trees = num_trees();
    // Walk w visits tree w / queries with query w % queries: tree-major, so summing each group's
    // leaves in walk order adds every query's trees in ascending order.
    const long walks = static_cast<long>(trees) * queries;
    std::int32_t at[kLockstep];     // node of each unfinished walk (the first `open` slots)
    int walk[kLockstep];            // which walk of the group a slot holds
    const float* leaf[kLockstep];   // leaf reached by walk i of the group
    int query[kLockstep];           // query of walk i of the group
    std::size_t steps = 0;
    for (long first = 0; first < walks; first += kLockstep) {
      const int n = walks - first < kLockstep ? static_cast<int>(walks - first) : kLockstep;
      for (int i = 0; i < n; ++i) {
        at[i] = roots_[static_cast<std::size_t>((first + i) / queries)];
        prefetch(at[i]);
        walk[i] = i;
        query[i] = static_cast<int>((first + i) % queries);
      }
      // One step down every unfinished walk per round; a finished walk's slot takes the last one's.
      for (int open = n; open > 0;) {
        for (int i = 0; i < open;) {
          const Node& node = nodes_[static_cast<std::size_t>(at[i])];
          ++steps;
          if (node.child < 0) {
            leaf[walk[i]] = leaves_.data() + static_cast<std::size_t>(node.leaf()) * ls;
            --open;
            at[i] = at[open];
            walk[i] = walk[open];
          } else {
            // Left (child) when φ > ε, else right (child + 1), without a branch.
            at[i] = node.child + static_cast<std::int32_t>(!(static_cast<float>(eval_at(query[walk[i]], node.feature)) > node.threshold));
            prefetch(at[i]);
            ++i;
          }
        }
      }
      for (int i = 0; i < n; ++i) {
        float* o = out + static_cast<std::size_t>(query[i]) * ls;
        for (std::size_t k = 0; k < ls; ++k) o[k] += leaf[i][k];
      }
    }
    if (visited) *visited += steps;
    const float inv = trees > 0 ? 1.0f / static_cast<float>(trees) : 0.0f;
    for (std::size_t k = 0; k < static_cast<std::size_t>(queries) * ls; ++k) out[k] *= inv;
  }

 public:
  /// Appends a tree given in local numbering (children and leaves relative to this tree).
  void append_tree(const std::vector<Node>& nodes, const std::vector<float>& leaves) {
    if (leaf_size_ <= 0 || leaves.size() % static_cast<std::size_t>(leaf_size_) != 0)
      throw std::invalid_argument("FlatForest: leaf array does not match the leaf size");
    const auto node_offset = static_cast<std::int32_t>(nodes_.size());
    const auto leaf_offset = static_cast<std::int32_t>(num_leaves());
    roots_.push_back(node_offset);
    for (Node n : nodes) {
      n.child = n.child >= 0 ? n.child + node_offset : -((n.leaf() + leaf_offset) + 1);
      nodes_.push_back(n);
    }
    leaves_.insert(leaves_.end(), leaves.begin(), leaves.end());
  }

  const std::vector<Node>& nodes() const { return nodes_; }
  const std::vector<std::int32_t>& roots() const { return roots_; }
  const std::vector<float>& leaves() const { return leaves_; }

  /// Rebuilds from raw arrays (the model-file loader); validates every index.
  static FlatForest from_arrays(int leaf_size, std::vector<Node> nodes, std::vector<std::int32_t> roots,
                                std::vector<float> leaves) {
    FlatForest f(leaf_size);
    if (leaf_size <= 0 || leaves.size() % static_cast<std::size_t>(leaf_size) != 0)
      throw std::runtime_error("forest: leaf array size " + std::to_string(leaves.size()) +
                               " is not a multiple of the leaf size " + std::to_string(leaf_size));
    const auto n_nodes = static_cast<std::int64_t>(nodes.size());
    const auto n_leaves = static_cast<std::int64_t>(leaves.size() / static_cast<std::size_t>(leaf_size));
    for (auto r : roots)
      if (r < 0 || r >= n_nodes) throw std::runtime_error("forest: root index " + std::to_string(r) + " out of range");
    for (std::int64_t i = 0; i < n_nodes; ++i) {
      const auto& n = nodes[static_cast<std::size_t>(i)];
      if (n.child >= 0 ? (n.child <= i || std::int64_t{n.child} + 1 >= n_nodes)
                       : (n.leaf() >= n_leaves))
        throw std::runtime_error("forest: node " + std::to_string(i) + " has an invalid child/leaf index");
    }
    f.nodes_ = std::move(nodes);
    f.roots_ = std::move(roots);
    f.leaves_ = std::move(leaves);
    return f;
  }

 private:
  int leaf_size_ = 0;
  std::vector<Node> nodes_;
  std::vector<std::int32_t> roots_;
  std::vector<float> leaves_;
};

}  // namespace liex::learn
