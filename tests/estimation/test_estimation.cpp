// End to end on rendered mice: cascade + learned metric + estimator, with the paper's ablations.
#include <gtest/gtest.h>

#include <cstdio>
#include <limits>

#include <liex/estimation/estimator.hpp>
#include <liex/learn/random_forest.hpp>
#include <liex/skeletons/mouse.hpp>

#include "estimation/rendered_set.hpp"

namespace {

using Model = liex::MouseSkeleton;
using Forest = liex::learn::RandomForestRegressor<liex::PoseIndexedFeature>;

double mean_error(const Model& model, const liex::JointArray<Model, Eigen::Vector3d>& p,
                  const liex::TrainingExample<Model>& ex) {
  double s = 0;
  for (int j = 0; j < model.num_joints(); ++j) s += (p[j] - ex.truth[j].translation()).norm();
  return s / model.num_joints();
}

TEST(Estimation, MouseCascadeAndMetricBeatTheirAblations) {
  const Model model;
  const auto train = liex_test::render_set(model, liex::render::Species::mouse, 300, 1, liex_test::mouse_view());
  const auto test = liex_test::render_set(model, liex::render::Species::mouse, 40, 2, liex_test::mouse_view());

  // Algorithm 2 on K = 6 initial poses per training image.
  std::vector<liex::TrainingInstance<Model>> instances;
  std::vector<liex::PoseCandidate<Model>> init;
  liex::Rng rng(3);
  for (std::size_t e = 0; e < train.examples.size(); ++e) {
    liex::initial_poses(model, train.starts[e], 6, rng, init);
    for (auto& c : init) instances.push_back({static_cast<int>(e), c});
  }
  liex::CascadeOptions co;
  co.rounds = 2;
  co.sampling.half_x = co.sampling.half_y = 50.0f;
  liex::learn::ForestParams fp;
  fp.trees = 3;
  fp.tree.max_depth = 12;
  fp.tree.candidate_features = 60;
  fp.tree.candidate_thresholds = 8;
  const auto cascade = liex::Cascade<Model, Forest>::train(model, train.examples, instances, co, fp);
  EXPECT_EQ(cascade.stages().size(), 4u * 2u);  // base + 3 spine joints, 2 rounds each

  liex::MetricOptions mo;
  mo.sampling.half_x = mo.sampling.half_y = 50.0f;
  liex::learn::ForestParams mp = fp;
  mp.trees = 8;
  mp.tree.max_depth = 16;
  mp.tree.candidate_features = 200;
  // The metric learns from perturbed truths and from the cascade's own candidates on images the
  // cascade was not trained on (on its training images it rarely shows its failure modes).
  const auto held_out = liex_test::render_set(model, liex::render::Species::mouse, 150, 5, liex_test::mouse_view());
  std::vector<liex::TrainingInstance<Model>> outputs;
  for (std::size_t e = 0; e < held_out.examples.size(); ++e) {
    liex::initial_poses(model, held_out.starts[e], 8, rng, init);
    for (auto& c : init) {
      cascade.apply(model, held_out.examples[e].view, c);
      outputs.push_back({static_cast<int>(e), c});
    }
  }
  const auto metric = liex::LearnedMetric<Model, Forest>::train(model, held_out.examples, mo, mp, outputs);

  liex::EstimatorOptions eo;
  eo.candidates = 10;
  liex::PoseEstimator<Model, Forest, Forest> estimator(model, cascade, metric, eo);
  liex::EstimatorWorkspace<Model> ws;
  auto evaluate = [&](const liex::EstimatorOptions& o) {
    estimator.set_options(o);
    double err = 0;
    liex::Rng r(4);
    for (std::size_t e = 0; e < test.examples.size(); ++e) {
      const auto res = estimator.estimate_view(test.examples[e].view, test.starts[e], r, ws);
      err += mean_error(model, res.positions, test.examples[e]);
    }
    return err / static_cast<double>(test.examples.size());
  };
  double init_err = 0;
  for (std::size_t e = 0; e < test.examples.size(); ++e) {
    liex::initial_poses(model, test.starts[e], 1, rng, init);
    liex::JointArray<Model, Eigen::Vector3d> p;
    for (int j = 0; j < 5; ++j) p[j] = init[0].position(j);
    init_err += mean_error(model, p, test.examples[e]);
  }
  init_err /= static_cast<double>(test.examples.size());
  const double liex_err = evaluate(eo);
  {
    // Diagnostic: the best candidate in hindsight (oracle selection) bounds what the metric can reach.
    double oracle = 0;
    std::vector<std::pair<double, double>> pairs;
    liex::Rng r(4);
    for (std::size_t e = 0; e < test.examples.size(); ++e) {
      estimator.estimate_view(test.examples[e].view, test.starts[e], r, ws);
      double best = 1e9;
      for (std::size_t k = 0; k < ws.candidates.size(); ++k) {
        const auto& c = ws.candidates[k];
        liex::JointArray<Model, Eigen::Vector3d> p;
        for (int j = 0; j < 5; ++j) p[j] = c.position(j);
        const double err = mean_error(model, p, test.examples[e]);
        best = std::min(best, err);
        pairs.push_back({ws.scores[k], err});
        if (k == 0 && e < 5) std::printf("  frame %zu:", e);
        if (e < 5) std::printf(" (%.1f|%.1f)", ws.scores[k], err);
        if (k + 1 == ws.candidates.size() && e < 5) std::printf("\n");
      }
      oracle += best;
    }
    std::printf("oracle candidate %.2f mm\n", oracle / static_cast<double>(test.examples.size()));
  }
  auto single = eo;
  single.candidates = 1;
  const double single_err = evaluate(single);
  auto average = eo;
  average.selection = liex::CandidateSelection::average;
  const double average_err = evaluate(average);
  // The consensus selection spans both: all candidates is the average, one is the metric's pick.
  auto consensus = eo;
  consensus.selection = liex::CandidateSelection::metric_consensus;
  consensus.consensus_fraction = 1.0;
  consensus.consensus_radius = std::numeric_limits<double>::infinity();  // no vote
  EXPECT_NEAR(evaluate(consensus), average_err, 1e-9);
  consensus.consensus_fraction = 0.1;  // 1 of K_t = 10
  EXPECT_NEAR(evaluate(consensus), liex_err, 1e-9);
  // The vote's radius: one far beyond the skeleton's size keeps every member of the share (the
  // same errors as no vote), one far below it leaves each candidate alone in its neighbourhood, so
  // the heaviest is the pick's (the lowest predicted error).
  consensus.consensus_fraction = 0.5;
  const double half_err = evaluate(consensus);
  consensus.consensus_radius = 1e6;
  EXPECT_EQ(evaluate(consensus), half_err);
  consensus.consensus_radius = 1e-9;
  EXPECT_NEAR(evaluate(consensus), liex_err, 1e-9);
  consensus.consensus_radius = 1.0;
  const double radius_err = evaluate(consensus);
  EXPECT_GT(estimator.size_mm(), 10.0);  // the mouse's home-pose joints spread ~19 mm around their centre
  EXPECT_LT(estimator.size_mm(), 30.0);
  consensus.consensus_radius = std::numeric_limits<double>::infinity();
  consensus.consensus_fraction = 0.3;
  const double consensus_err = evaluate(consensus);
  std::printf("mouse (300 train / 40 test): initial %.2f mm, K_t=1 %.2f mm, average %.2f mm, Lie-X %.2f mm, "
              "consensus of 3 %.2f mm, of 5 %.2f mm, vote of 5 (radius 1) %.2f mm\n",
              init_err, single_err, average_err, liex_err, consensus_err, half_err, radius_err);
  EXPECT_LT(consensus_err, single_err);
  // Measured with these small settings: initial 20.0, K_t=1 15.4, average 12.6, Lie-X 11.6 mm,
  // oracle 4.9 mm — the metric is what limits this configuration (it still confuses some
  // head/tail-reversed candidates). Asserted: the pipeline roughly halves the initial error and
  // multiple initial poses with the metric beat a single initial pose.
  EXPECT_LT(liex_err, 0.6 * init_err);
  EXPECT_LT(liex_err, single_err);
  (void)average_err;
}

}  // namespace
