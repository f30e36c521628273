// Random forests and ferns over a dense feature space: accuracy, determinism, plug-in concepts.
#include <gtest/gtest.h>

#include <atomic>

#include <liex/learn/dense_features.hpp>
#include <liex/learn/random_ferns.hpp>
#include <liex/learn/random_forest.hpp>

namespace {

using liex::learn::DenseFeature;
using liex::learn::DenseFeatureSpace;
using Forest = liex::learn::RandomForestRegressor<DenseFeature>;
using Ferns = liex::learn::RandomFernRegressor<DenseFeature>;

static_assert(liex::learn::TrainableRegressor<Forest, DenseFeatureSpace>);
static_assert(liex::learn::TrainableRegressor<Ferns, DenseFeatureSpace>);
static_assert(liex::learn::Classifier<liex::learn::RandomForestClassifier<DenseFeature>>);

// y = (x0 > 0.5 ? 1 : −1, 2·x1) with three distractor dimensions.
void make_regression(int n, std::uint64_t seed, Eigen::MatrixXf& x, Eigen::MatrixXf& y) {
  liex::Rng rng(seed);
  x.resize(5, n);
  y.resize(2, n);
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < 5; ++d) x(d, i) = static_cast<float>(liex::uniform01(rng));
    y(0, i) = x(0, i) > 0.5f ? 1.0f : -1.0f;
    y(1, i) = 2.0f * x(1, i);
  }
}

template <class Model>
void expect_accurate_regression(const Model& model, double tol0, double tol1) {
  Eigen::MatrixXf x, y;
  make_regression(500, 77, x, y);
  double e0 = 0, e1 = 0;
  for (int i = 0; i < x.cols(); ++i) {
    float out[2];
    const Eigen::VectorXf q = x.col(i);
    model.predict(DenseFeatureSpace::evaluator(q), out);
    e0 += std::abs(out[0] - y(0, i));
    e1 += std::abs(out[1] - y(1, i));
  }
  EXPECT_LT(e0 / double(x.cols()), tol0);
  EXPECT_LT(e1 / double(x.cols()), tol1);
}

TEST(RandomForest, LearnsAPiecewiseFunction) {
  Eigen::MatrixXf x, y;
  make_regression(3000, 1, x, y);
  const DenseFeatureSpace fs(x);
  liex::learn::ForestParams p;
  p.trees = 8;
  p.tree.max_depth = 14;
  p.tree.candidate_features = 5;
  p.tree.leaf_mode = liex::learn::LeafMode::mean;
  const auto model = Forest::train(fs, y, p);
  EXPECT_EQ(model.output_dim(), 2);
  EXPECT_EQ(model.forest().num_trees(), 8);
  expect_accurate_regression(model, 0.05, 0.06);
}

TEST(RandomForest, MeanShiftLeavesAlsoLearn) {
  Eigen::MatrixXf x, y;
  make_regression(3000, 2, x, y);
  const DenseFeatureSpace fs(x);
  liex::learn::ForestParams p;
  p.trees = 6;
  p.tree.max_depth = 12;
  p.tree.candidate_features = 5;
  const auto model = Forest::train(fs, y, p);  // mean-shift leaves are the default
  expect_accurate_regression(model, 0.05, 0.08);
}

template <class Node>
bool same_nodes(const std::vector<Node>& a, const std::vector<Node>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].feature.dim != b[i].feature.dim || a[i].threshold != b[i].threshold || a[i].child != b[i].child)
      return false;
  return true;
}

TEST(RandomForest, IdenticalForOneAndTwoThreads) {
  Eigen::MatrixXf x, y;
  make_regression(2000, 3, x, y);
  const DenseFeatureSpace fs(x);
  liex::learn::ForestParams p;
  p.trees = 3;
  p.tree.candidate_features = 5;
  p.seed = 123;
  p.threads = 1;
  const auto a = Forest::train(fs, y, p);
  p.threads = 2;
  const auto b = Forest::train(fs, y, p);
  EXPECT_TRUE(same_nodes(a.forest().nodes(), b.forest().nodes()));
  EXPECT_EQ(a.forest().leaves(), b.forest().leaves());
  EXPECT_EQ(a.forest().roots(), b.forest().roots());
  p.seed = 124;
  const auto c = Forest::train(fs, y, p);
  EXPECT_FALSE(same_nodes(a.forest().nodes(), c.forest().nodes()));
}

// predict_mean walks up to kLockstep trees together; it must equal the tree-by-tree sum exactly
// (same leaves, summed in tree order) and count the same nodes, across group boundaries.
TEST(RandomForest, LockstepWalkEqualsTreeByTreeWalk) {
  Eigen::MatrixXf x, y;
  make_regression(600, 5, x, y);
  const DenseFeatureSpace fs(x);
  for (int trees : {1, 15, 16, 17, 37}) {
    liex::learn::ForestParams p;
    p.trees = trees;
    p.tree.candidate_features = 3;
    p.tree.max_depth = 9;
    p.seed = 40 + static_cast<std::uint64_t>(trees);
    const auto model = Forest::train(fs, y, p);
    const auto& forest = model.forest();
    for (int i = 0; i < 50; ++i) {
      const Eigen::VectorXf q = x.col(i * 7);
      const auto eval = DenseFeatureSpace::evaluator(q);
      float expected[2] = {0, 0};
      std::size_t expected_nodes = 0, nodes = 0;
      for (int t = 0; t < forest.num_trees(); ++t) {
        const float* leaf = forest.leaf_for(t, eval, &expected_nodes);
        expected[0] += leaf[0];
        expected[1] += leaf[1];
      }
      const float inv = 1.0f / static_cast<float>(trees);
      float out[2];
      forest.predict_mean(eval, out, &nodes);
      EXPECT_EQ(out[0], expected[0] * inv) << trees << " trees, query " << i;
      EXPECT_EQ(out[1], expected[1] * inv) << trees << " trees, query " << i;
      EXPECT_EQ(nodes, expected_nodes);
    }
  }
}

TEST(RandomForest, ClassifiesBlobs) {
  liex::Rng rng(4);
  const int n = 1500;
  Eigen::MatrixXf x(2, n);
  std::vector<int> labels(n);
  const float centres[3][2] = {{0, 0}, {4, 0}, {0, 4}};
  for (int i = 0; i < n; ++i) {
    const int k = i % 3;
    labels[static_cast<std::size_t>(i)] = k;
    for (int d = 0; d < 2; ++d) x(d, i) = centres[k][d] + liex::standard_normal<float>(rng);
  }
  const DenseFeatureSpace fs(x);
  liex::learn::ForestParams p;
  p.trees = 20;
  p.tree.max_depth = 10;
  p.tree.candidate_features = 2;
  const auto model = liex::learn::RandomForestClassifier<DenseFeature>::train(fs, labels, 3, p);
  int correct = 0;
  for (int i = 0; i < 600; ++i) {
    const int k = i % 3;
    Eigen::Vector2f q(centres[k][0] + liex::standard_normal<float>(rng), centres[k][1] + liex::standard_normal<float>(rng));
    correct += model.predict(DenseFeatureSpace::evaluator(q)) == k;
    float prob[3];
    model.predict_proba(DenseFeatureSpace::evaluator(q), prob);
    EXPECT_NEAR(prob[0] + prob[1] + prob[2], 1.0f, 1e-5f);
  }
  // Bayes accuracy for these blobs is ≈ 0.98 (nearest-centre, σ = 1, separation 4); demand ≥ 0.95.
  EXPECT_GE(correct / 600.0, 0.95);
}

TEST(RandomFerns, LearnThroughTheSameInterface) {
  Eigen::MatrixXf x, y;
  make_regression(3000, 5, x, y);
  const DenseFeatureSpace fs(x);
  liex::learn::FernParams p;
  p.ferns = 60;
  p.depth = 6;
  p.candidate_features = 5;
  const auto model = Ferns::train(fs, y, p);
  EXPECT_EQ(model.output_dim(), 2);
  expect_accurate_regression(model, 0.15, 0.15);
  p.threads = 1;
  const auto a = Ferns::train(fs, y, p);
  p.threads = 2;
  const auto b = Ferns::train(fs, y, p);
  EXPECT_EQ(a.thresholds(), b.thresholds());
  EXPECT_EQ(a.leaves(), b.leaves());
}

TEST(MeanShift, FindsTheDominantMode) {
  liex::Rng rng(6);
  Eigen::MatrixXf pts(1, 100);
  for (int i = 0; i < 70; ++i) pts(0, i) = 0.3f * liex::standard_normal<float>(rng);
  for (int i = 70; i < 100; ++i) pts(0, i) = 10.0f + 0.3f * liex::standard_normal<float>(rng);
  liex::learn::MeanShiftOptions o;
  o.bandwidth = 0.5f;
  const auto mode = liex::learn::mean_shift_mode(pts, o);
  EXPECT_NEAR(mode(0), 0.0f, 0.15f);  // the mean would be ≈ 3
  EXPECT_NEAR(pts.row(0).mean(), 3.0f, 0.2f);
}

TEST(RandomForest, RejectsBadInput) {
  Eigen::MatrixXf x(2, 10), y(1, 9);
  x.setZero();
  y.setZero();
  const DenseFeatureSpace fs(x);
  EXPECT_THROW(Forest::train(fs, y, {}), std::invalid_argument);
  Eigen::MatrixXf ynan = Eigen::MatrixXf::Constant(1, 10, std::nanf(""));
  EXPECT_THROW(Forest::train(fs, ynan, {}), std::invalid_argument);
  EXPECT_THROW(liex::learn::RandomForestClassifier<DenseFeature>::train(fs, std::vector<int>(10, 5), 3, {}),
               std::invalid_argument);
  // Constant features cannot split: the forest degenerates to one leaf per tree holding the mean.
  Eigen::MatrixXf yc = Eigen::MatrixXf::Constant(1, 10, 2.5f);
  liex::learn::ForestParams p;
  p.trees = 2;
  p.tree.leaf_mode = liex::learn::LeafMode::mean;
  const auto m = Forest::train(fs, yc, p);
  EXPECT_EQ(m.forest().num_nodes(), 2u);
  float out = 0;
  const Eigen::Vector2f q(0, 0);
  m.predict(DenseFeatureSpace::evaluator(q), &out);
  EXPECT_FLOAT_EQ(out, 2.5f);
}

TEST(ThreadPool, CoversEveryIndexOnceAndPropagatesErrors) {
  liex::ThreadPool pool(2);
  std::vector<std::atomic<int>> hits(1000);
  pool.parallel_for(0, 1000, [&](std::ptrdiff_t i) { hits[static_cast<std::size_t>(i)]++; }, 7);
  for (auto& h : hits) EXPECT_EQ(h.load(), 1);
  EXPECT_THROW(pool.parallel_for(0, 100, [](std::ptrdiff_t i) { if (i == 50) throw std::runtime_error("x"); }),
               std::runtime_error);
  int sum = 0;
  pool.parallel_for(0, 10, [&](std::ptrdiff_t) {}, 100);  // inline path
  for (int r = 0; r < 50; ++r) pool.parallel_for(0, 4, [&](std::ptrdiff_t) {});  // repeated jobs
  EXPECT_EQ(sum, 0);
}

}  // namespace
