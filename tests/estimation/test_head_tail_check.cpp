// The head/tail check R_o: a forest trained on perturbed truths and perturbed reversed truths of
// rendered mice tells, on mice it has not seen, the true pose from the same body with head and tail
// swapped; the expected error it feeds the candidate ranking.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include <liex/estimation/estimator.hpp>
#include <liex/learn/random_forest.hpp>
#include <liex/skeletons/hand.hpp>
#include <liex/skeletons/mouse.hpp>

#include "estimation/rendered_set.hpp"
#include "learn/mean_leaf_forest.hpp"

namespace {

using Model = liex::MouseSkeleton;
using Forest = liex::learn::RandomForestRegressor<liex::PoseIndexedFeature>;

liex::learn::ForestParams check_forest() { return liex_test::mean_leaf_forest(8, 12, 200, 31); }

TEST(HeadTailCheck, TellsTheTruthFromTheReversedTruthOnUnseenMice) {
  const Model model;
  const auto train = liex_test::render_set(model, liex::render::Species::mouse, 200, 41, liex_test::mouse_view());
  const auto test = liex_test::render_set(model, liex::render::Species::mouse, 40, 42, liex_test::mouse_view());
  liex::HeadTailCheckOptions o;
  o.pairs_per_image = 6;
  o.sampling.half_x = o.sampling.half_y = 50.0f;
  o.seed = 32;
  const auto check = liex::HeadTailCheck<Model, Forest>::train(model, train.examples, o, check_forest());
  // Reversed mice are far off the truth (the spine is 60–70 mm long).
  EXPECT_GT(check.reversed_error_mm(), 15.0f);
  EXPECT_LT(check.reversed_error_mm(), 80.0f);

  std::vector<liex::FeatureAnchor> anchors(static_cast<std::size_t>(2 * model.num_joints()));
  int right = 0;
  double p_truth = 0, p_reversed = 0;
  for (const auto& ex : test.examples) {
    const liex::PoseCandidate<Model> truth(model, ex.truth_params, ex.truth_scale);
    const liex::PoseCandidate<Model> reversed(model, liex::reversed_pose(model, ex.truth_params, ex.truth_scale),
                                              ex.truth_scale);
    EXPECT_GT(liex::mean_joint_distance(model, reversed.frames, ex.truth), 10.0);
    const liex::PoseCandidate<Model>* both[2] = {&truth, &reversed};
    float p[2] = {-1, -1};
    check.predict_batch(model, ex.view, std::span<const liex::PoseCandidate<Model>* const>(both, 2), anchors.data(), p);
    for (float x : p) {
      EXPECT_GE(x, 0.0f);
      EXPECT_LE(x, 1.0f);
    }
    right += (p[0] < 0.5f) + (p[1] > 0.5f);
    p_truth += p[0];
    p_reversed += p[1];
  }
  const auto n = static_cast<double>(test.examples.size());
  std::printf("head/tail check on %d unseen mice: %d of %d poses right; mean P(reversed) truth %.3f, reversed truth %.3f; "
              "E_rev %.2f mm\n",
              static_cast<int>(n), right, static_cast<int>(2 * n), p_truth / n, p_reversed / n,
              static_cast<double>(check.reversed_error_mm()));
  EXPECT_GE(right, static_cast<int>(0.85 * 2 * n));
  EXPECT_GT(p_reversed / n - p_truth / n, 0.4);
}

TEST(HeadTailCheck, ExpectedErrorMovesProbablyReversedCandidatesTowardsTheReversedError) {
  EXPECT_FLOAT_EQ(liex::expected_error_mm(3.0f, 0.0f, 30.0f), 3.0f);
  EXPECT_FLOAT_EQ(liex::expected_error_mm(3.0f, 1.0f, 30.0f), 30.0f);
  EXPECT_FLOAT_EQ(liex::expected_error_mm(3.0f, 0.5f, 30.0f), 16.5f);
  // A candidate the metric already scores worse than a reversed body keeps its score.
  EXPECT_FLOAT_EQ(liex::expected_error_mm(40.0f, 0.9f, 30.0f), 40.0f);
  // Monotone in the probability.
  EXPECT_LT(liex::expected_error_mm(5.0f, 0.2f, 30.0f), liex::expected_error_mm(5.0f, 0.3f, 30.0f));
  // NaN in, NaN out (the ranking puts NaN scores last).
  EXPECT_TRUE(std::isnan(liex::expected_error_mm(std::numeric_limits<float>::quiet_NaN(), 0.5f, 30.0f)));
}

TEST(HeadTailCheck, RejectsBranchedSkeletonsAndEmptyTrainingSets) {
  const liex::HandSkeleton hand;
  std::vector<liex::TrainingExample<liex::HandSkeleton>> one(1);
  try {
    (void)liex::HeadTailCheck<liex::HandSkeleton, Forest>::train(hand, one, {}, check_forest());
    ADD_FAILURE() << "no exception for the hand";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not a serial chain"), std::string::npos) << e.what();
  }
  using Check = liex::HeadTailCheck<Model, Forest>;
  EXPECT_THROW((void)Check::train(Model(), {}, {}, check_forest()), std::invalid_argument);
}

}  // namespace
