// Initial poses (SPEC §3): home pose at the start point, in-plane angles over (−π, π), scale in [0.9, 1.1].
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <liex/estimation/initial_poses.hpp>
#include <liex/skeletons/fish.hpp>
#include <liex/skeletons/mouse.hpp>

namespace {

TEST(InitialPoses, HomePoseAtTheStartTurnedInPlaneAndScaled) {
  const liex::MouseSkeleton model;
  const Eigen::Vector3d start(12.0, -30.0, 850.0);
  liex::Rng rng(1);
  std::vector<liex::PoseCandidate<liex::MouseSkeleton>> poses;
  liex::initial_poses(model, start, 40, rng, poses);
  ASSERT_EQ(poses.size(), 40u);
  std::vector<double> angles;
  for (const auto& c : poses) {
    EXPECT_GE(c.scale, 0.9);
    EXPECT_LE(c.scale, 1.1);
    // The home centroid sits at the start point.
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (int j = 0; j < model.num_joints(); ++j) centroid += c.position(j);
    EXPECT_LT((centroid / model.num_joints() - start).norm(), 1e-9);
    // Bones stay straight (home pose) and in the image plane: every joint at the start's depth.
    for (int j = 0; j < model.num_joints(); ++j) EXPECT_NEAR(c.position(j).z(), start.z(), 1e-9);
    // The object's z axis points toward the camera (top view).
    EXPECT_NEAR(c.frames[0].rotation()(2, 2), -1.0, 1e-12);
    const Eigen::Vector3d bone = c.position(4) - c.position(0);
    EXPECT_NEAR(bone.norm(), c.scale * (13.251 + 11.350 + 12.252 + 17.456), 1e-6);
    angles.push_back(std::atan2(bone.y(), bone.x()));
  }
  // Stratified angles: one in each of the 40 sectors of the circle.
  std::vector<int> sector(40, 0);
  for (double a : angles) {
    const double t = (a + std::numbers::pi) / (2 * std::numbers::pi);
    sector[static_cast<std::size_t>(std::min(39.0, std::floor(t * 40)))]++;
  }
  for (int s : sector) EXPECT_EQ(s, 1);
}

TEST(InitialPoses, BasePlacementOption) {
  const liex::FishSkeleton model;
  const Eigen::Vector3d start(0, 0, 430);
  liex::InitialPoseOptions o;
  o.centre_skeleton = false;
  liex::Rng rng(2);
  std::vector<liex::PoseCandidate<liex::FishSkeleton>> poses;
  liex::initial_poses(model, start, 5, rng, poses, o);
  for (const auto& c : poses) EXPECT_LT((c.position(0) - start).norm(), 1e-9);  // the paper's literal form
}

TEST(InitialPoses, BothFacesTurnsOddCandidatesOver) {
  const liex::MouseSkeleton model;
  const Eigen::Vector3d start(0, 0, 850);
  liex::InitialPoseOptions o;
  o.both_faces = true;
  liex::Rng rng(3);
  std::vector<liex::PoseCandidate<liex::MouseSkeleton>> poses;
  liex::initial_poses(model, start, 6, rng, poses, o);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    // Even candidates face the camera with the object's z axis (camera z = −1), odd ones are turned
    // over about the body's long axis (+1); both keep the body in the image plane at the start.
    EXPECT_NEAR(poses[i].frames[0].rotation()(2, 2), i % 2 == 0 ? -1.0 : 1.0, 1e-12) << i;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (int j = 0; j < model.num_joints(); ++j) centroid += poses[i].position(j);
    EXPECT_LT((centroid / model.num_joints() - start).norm(), 1e-9);
  }
}

}  // namespace
