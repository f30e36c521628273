// The learned metric's training perturbations (metric.hpp): the reversed-body perturbation for
// serial chains, and the paper's recipe left unchanged when it is off.
#include <gtest/gtest.h>

#include <liex/estimation/initial_poses.hpp>
#include <liex/estimation/metric.hpp>
#include <liex/skeletons/fish.hpp>
#include <liex/skeletons/hand.hpp>
#include <liex/skeletons/mouse.hpp>

namespace {

/// A bent pose lying in a top view at 850 mm: an initial pose with every joint DoF turned a little.
template <class M>
liex::PoseCandidate<M> bent_pose(const M& model, std::uint64_t seed, double scale) {
  liex::Rng rng(seed);
  std::vector<liex::PoseCandidate<M>> poses;
  liex::initial_poses(model, Eigen::Vector3d(10.0, -20.0, 850.0), 1, rng, poses);
  typename M::Params p = poses[0].params;
  for (int i = 6; i < model.num_dofs(); ++i) p(i) += 0.08 * liex::standard_normal<double>(rng);
  return liex::PoseCandidate<M>(model, p, scale);
}

template <class M>
double max_reversal_gap(const M& model, const liex::PoseCandidate<M>& truth, const liex::PoseCandidate<M>& r) {
  double worst = 0;
  const int n = model.num_joints();
  for (int j = 0; j < n; ++j) worst = std::max(worst, (r.position(j) - truth.position(n - 1 - j)).norm());
  return worst;
}

TEST(MetricPerturbation, ReversedPoseSwapsHeadAndTail) {
  {
    const liex::FishSkeleton model;  // equal bones: the reversed body lies exactly on the true one
    const auto truth = bent_pose(model, 3, 0.9);
    const liex::PoseCandidate<liex::FishSkeleton> r(model, liex::reversed_pose(model, truth.params, truth.scale), truth.scale);
    EXPECT_LT(max_reversal_gap(model, truth, r), 0.05);
    EXPECT_GT((r.position(0) - truth.position(0)).norm(), 20.0);  // the base moved to the tail
    // The truth's side stays up.
    EXPECT_GT(r.frames[0].rotation().col(2).dot(truth.frames[0].rotation().col(2)), 0.9);
  }
  {
    const liex::MouseSkeleton model;  // unequal bones (13–17 mm): near, not on, the true joints
    const auto truth = bent_pose(model, 4, 1.0);
    const liex::PoseCandidate<liex::MouseSkeleton> r(model, liex::reversed_pose(model, truth.params, truth.scale), truth.scale);
    EXPECT_LT(max_reversal_gap(model, truth, r), 6.0);
    EXPECT_GT(liex::mean_joint_distance(model, r.frames, truth.frames), 20.0);
  }
  const liex::HandSkeleton hand;
  EXPECT_FALSE(liex::is_serial_chain(hand));
  EXPECT_THROW(liex::reversed_pose(hand, liex::HandSkeleton::Params::Zero().eval(), 1.0), std::invalid_argument);
}

TEST(MetricPerturbation, ReversedShareAndTheUnchangedDefault) {
  const liex::MouseSkeleton model;
  const auto truth = bent_pose(model, 5, 1.0);
  liex::PerturbationOptions all;
  all.reversed = 1.0;
  all.translation_mm = 0.0, all.rotation_rad = 0.0, all.joint_rad = 0.0, all.scale_log = 0.0;
  liex::Rng rng(7);
  for (int k = 0; k < 5; ++k) {
    const auto c = liex::perturb_pose(model, truth.params, truth.scale, all, rng);
    EXPECT_LT((c.position(0) - truth.position(4)).norm(), 6.0) << k;  // base on the true end joint
  }
  // A share: about that fraction of the perturbed poses is reversed (flips off, so nothing else
  // moves the base onto the end joint).
  liex::PerturbationOptions some;
  some.reversed = 0.3;
  some.uniform_rotation = 0.0;
  some.translation_mm = 1.0;
  int reversed = 0;
  for (int k = 0; k < 400; ++k) {
    const auto c = liex::perturb_pose(model, truth.params, truth.scale, some, rng);
    reversed += (c.position(0) - truth.position(4)).norm() < 15.0;
  }
  EXPECT_NEAR(reversed / 400.0, 0.3, 0.07);
  EXPECT_EQ(liex::PerturbationOptions{}.reversed, 0.0);  // the paper's recipe by default
}

}  // namespace
