// The hand pose sampler's orientation prior against the real NYU labels: the base tilts it draws
// (pitch about the palm's x axis, roll about its long axis) and those of the 200 labelled NYU test
// frames, fitted rigidly to the skeleton's palm points.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "common/test_data.hpp"
#include "liex/eval/joint_error.hpp"
#include "liex/io/pose_sequence.hpp"
#include "liex/kinematics/forward_kinematics.hpp"
#include "liex/kinematics/kabsch.hpp"
#include "liex/render/pose_sampler.hpp"
#include "liex/render/setups.hpp"
#include "liex/skeletons/hand.hpp"

namespace {

using liex::render::RandomPoseSource;

TEST(HandPrior, TiltRecoversThePitchAndRollOfFacing) {
  liex::Rng rng(11);
  for (int i = 0; i < 2000; ++i) {
    const double phi = liex::uniform<double>(rng, -std::numbers::pi, std::numbers::pi);
    const double pitch = liex::uniform<double>(rng, -89.0, 89.0), roll = liex::uniform<double>(rng, -179.0, 179.0);
    const double rad = std::numbers::pi / 180.0;
    const Eigen::Vector2d t = RandomPoseSource::tilt_deg(RandomPoseSource::facing(phi, pitch * rad, roll * rad).matrix());
    ASSERT_NEAR(t(0), pitch, 1e-7) << "sample " << i;
    ASSERT_NEAR(t(1), roll, 1e-7) << "sample " << i;
  }
}

TEST(HandPrior, SampledHandsShowThePalmWithinTheStatedTilts) {
  auto source = liex::render::make_pose_source(liex::render::setups::hand());
  liex::Rng rng(5);
  double max_pitch = 0, max_roll = 0;
  for (int i = 0; i < 1000; ++i) {
    const auto& s = source.sample(rng);
    const Eigen::Vector2d t = RandomPoseSource::tilt_deg(s.frames[0].rotation());
    ASSERT_LE(std::abs(t(0)), source.hand.pitch_deg + 1e-9);
    ASSERT_LE(std::abs(t(1)), source.hand.roll_deg + 1e-9);
    max_pitch = std::max(max_pitch, std::abs(t(0)));
    max_roll = std::max(max_roll, std::abs(t(1)));
  }
  EXPECT_GT(max_pitch, 0.95 * source.hand.pitch_deg);  // the whole range is drawn
  EXPECT_GT(max_roll, 0.95 * source.hand.roll_deg);
  EXPECT_LT(source.hand.roll_deg, 90.0);  // the palm, never the back of the hand, faces the camera
}

TEST(HandPrior, CoversTheTiltsOfTheRealNyuFrames) {
  LIEX_REQUIRE_DATA("nyu/nyu_test_groundtruth_label_first200.txt");
  const auto labels = liex::uvd_to_xyz(
      liex::read_pose_sequence(liex_test::data_dir() / "nyu/nyu_test_groundtruth_label_first200.txt", 14),
      liex::cameras::nyu_kinect<double>());
  const liex::HandSkeleton model;
  std::vector<liex::SE3d> home(static_cast<std::size_t>(model.num_joints()));
  liex::forward_kinematics(model, liex::HandSkeleton::Params::Zero().eval(), std::span<liex::SE3d>(home));
  // The points rigid with the palm, as indices of the NYU 14: palm, wrist 1, wrist 2 and the
  // index, middle, ring and pinky roots.
  const int rigid[] = {13, 12, 11, 7, 5, 3, 1};
  const RandomPoseSource source = liex::render::make_pose_source(liex::render::setups::hand());
  double min_pitch = 90, max_pitch = -90, max_abs_roll = 0, residual_sum = 0;
  for (int f = 0; f < labels.frames; ++f) {
    liex::RigidAlignment<double> fit;
    for (int k : rigid) fit.add(home[static_cast<std::size_t>(liex::HandTopology::nyu14[k])].translation(), labels.joint(f, k));
    const liex::SE3d camera_T_palm = fit.solve();
    double residual = 0;
    for (int k : rigid)
      residual += (camera_T_palm * home[static_cast<std::size_t>(liex::HandTopology::nyu14[k])].translation() - labels.joint(f, k)).norm();
    residual_sum += residual / 7.0;
    const Eigen::Vector2d t = RandomPoseSource::tilt_deg(camera_T_palm.rotation());
    min_pitch = std::min(min_pitch, t(0));
    max_pitch = std::max(max_pitch, t(0));
    max_abs_roll = std::max(max_abs_roll, std::abs(t(1)));
  }
  ASSERT_EQ(labels.frames, 200);
  EXPECT_LT(residual_sum / labels.frames, 12.0);  // the palm points fit a rigid palm (mm)
  // Measured: pitch 10.5…40.0°, |roll| ≤ 18.6° — inside the sampler's ±40° and ±60°.
  EXPECT_GE(min_pitch, -source.hand.pitch_deg);
  EXPECT_LE(max_pitch, source.hand.pitch_deg + 0.5);
  EXPECT_LE(max_abs_roll, source.hand.roll_deg);
  EXPECT_GT(max_abs_roll, 10.0);  // the frames do turn about the palm's long axis
}

}  // namespace
