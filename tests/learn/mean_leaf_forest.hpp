// Forest parameters of the small mean-leaf regressors the tests train (learned metrics, head/tail
// checks): `trees` trees of depth `depth`, `features` candidate tests per node with
// `thresholds` thresholds each, leaves holding the mean.
#pragma once

#include <cstdint>

#include <liex/learn/random_forest.hpp>

namespace liex_test {

inline liex::learn::ForestParams mean_leaf_forest(int trees, int depth, int features, std::uint64_t seed,
                                                  int thresholds = 8) {
  liex::learn::ForestParams fp;
  fp.trees = trees;
  fp.tree.max_depth = depth;
  fp.tree.candidate_features = features;
  fp.tree.candidate_thresholds = thresholds;
  fp.tree.leaf_mode = liex::learn::LeafMode::mean;
  fp.seed = seed;
  return fp;
}

}  // namespace liex_test
