// Action descriptors: resampling, temporal pyramid, dimensions, invariance, short and incomplete
// sequences, and measured-joint input through pose fitting.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "action/action_test_util.hpp"
#include "common/test_data.hpp"
#include "liex/action/descriptor.hpp"
#include "liex/action/fit_sequence.hpp"
#include "liex/kinematics/skeleton_json.hpp"
#include "liex/skeletons.hpp"

using namespace liex;
using action_test::pi;

namespace {

RuntimeSkeleton<double> shipped(const std::string& name) {
  return load_skeleton<double>(liex_test::skeleton_dir() / (name + ".json"));
}

}  // namespace

// ---- dimensions ----

TEST(ActionDimensions, FishCompactIs252AndJointBaselineIs888) {
  const FishSkeleton fish;
  ActionDescriptorOptions o;
  o.compact = CompactLieForm::fish();
  ActionDescriptor<FishSkeleton> d(fish, o);
  // 7 segments × (mean, std) × (base twist 6 + mean twist of joints 2–10 (6) + of joints 11–21 (6)).
  EXPECT_EQ(d.lie_frame_dims(), 18);
  EXPECT_EQ(d.segments().size(), 7u);
  EXPECT_EQ(d.lie_dims(), 252);
  // 7 × 2 × (21 joints × 3) + 6 (mean base location and orientation).
  EXPECT_EQ(d.joint_frame_dims(), 63);
  EXPECT_EQ(d.joint_dims(), 888);
  EXPECT_EQ(d.dims(ActionFeatureKind::both), 252 + 888);
  Rng rng(3);
  const auto v = d.compute(action_test::fish_track(fish, 40, 0, rng), ActionFeatureKind::both);
  EXPECT_EQ(v.size(), 1140);
  EXPECT_TRUE(v.allFinite());
}

TEST(ActionDimensions, GenericFullFormForEverySkeleton) {
  // Full Lie form: 14 × 12·J; joints: 14 × 3·J + 6.
  auto check = [](const auto& model, int joints) {
    using M = std::decay_t<decltype(model)>;
    ActionDescriptor<M> d(model);
    EXPECT_EQ(model.num_joints(), joints);
    EXPECT_EQ(d.lie_dims(), 168 * joints) << joints;
    EXPECT_EQ(d.joint_dims(), 42 * joints + 6) << joints;
    Rng rng(static_cast<std::uint64_t>(joints));
    const auto v = d.compute(action_test::smooth_random_track(model, 20, rng), ActionFeatureKind::both);
    EXPECT_EQ(v.size(), 210 * joints + 6);
    EXPECT_TRUE(v.allFinite());
  };
  check(FishSkeleton(), 21);    // 3528 / 888
  check(MouseSkeleton(), 5);    // 840 / 216
  check(HandSkeleton(), 23);    // 3864 / 972
  check(shipped("kinect_sdk20"), 20);  // 3360 / 846
  check(shipped("florence3d15"), 15);  // 2520 / 636
  check(shipped("fish"), 21);
}

TEST(ActionDimensions, CompactGroupsAreValidated) {
  const MouseSkeleton mouse;
  ActionDescriptorOptions o;
  o.compact = CompactLieForm{{{1, 2}, {3, 4}}, GroupTwist::temporal};
  EXPECT_EQ(ActionDescriptor<MouseSkeleton>(mouse, o).lie_dims(), 14 * 18);
  o.compact = CompactLieForm{{{0, 1}}, GroupTwist::relative};  // the base has no previous joint
  EXPECT_THROW(ActionDescriptor<MouseSkeleton>(mouse, o), std::invalid_argument);
  o.compact = CompactLieForm{{{1, 5}}, GroupTwist::relative};  // no joint 5
  EXPECT_THROW(ActionDescriptor<MouseSkeleton>(mouse, o), std::invalid_argument);
  o.compact = CompactLieForm{{{}}, GroupTwist::relative};
  EXPECT_THROW(ActionDescriptor<MouseSkeleton>(mouse, o), std::invalid_argument);
}

// ---- temporal pyramid ----

TEST(TemporalPyramid, SegmentsAndMeanStd) {
  const std::vector<int> levels{4, 2, 1};
  const auto segs = pyramid_segments(32, levels);
  ASSERT_EQ(segs.size(), 7u);
  const int expect[7][2] = {{0, 8}, {8, 16}, {16, 24}, {24, 32}, {0, 16}, {16, 32}, {0, 32}};
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(segs[static_cast<std::size_t>(i)].begin, expect[i][0]);
    EXPECT_EQ(segs[static_cast<std::size_t>(i)].end, expect[i][1]);
  }
  // Row 0 = frame index, row 1 = constant 5 + 1000 (a large offset: two-pass std stays exact).
  Eigen::MatrixXd f(2, 32);
  for (int k = 0; k < 32; ++k) f.col(k) << k, 1005.0;
  Eigen::VectorXf out(pyramid_dims(2, levels));
  temporal_pyramid(f, std::span<const PyramidSegment>(segs), out);
  ASSERT_EQ(out.size(), 28);
  // Segment [0, 8): mean 3.5, std √((8² − 1)/12) = √5.25; layout [mean(2), std(2)] per segment.
  EXPECT_NEAR(out(0), 3.5, 1e-6);
  EXPECT_NEAR(out(1), 1005.0, 1e-4);
  EXPECT_NEAR(out(2), std::sqrt(5.25), 1e-6);
  EXPECT_EQ(out(3), 0.0f);
  EXPECT_NEAR(out(4 * 3), 27.5, 1e-6);                       // segment [24, 32)
  EXPECT_NEAR(out(4 * 5), 23.5, 1e-6);                       // segment [16, 32)
  EXPECT_NEAR(out(4 * 6 + 2), std::sqrt((32.0 * 32 - 1) / 12), 1e-5);  // whole sequence
  EXPECT_THROW(pyramid_segments(3, levels), std::invalid_argument);
}

// ---- resampling ----

TEST(ActionResample, EndpointsAreTheInputEnds) {
  const auto kinect = shipped("kinect_sdk20");
  Rng rng(11);
  const auto track = action_test::smooth_random_track(kinect, 13, rng);
  const auto r = resample_track(kinect, track, 32);
  ASSERT_EQ(r.size(), 32);
  EXPECT_EQ(r.params.front(), track.params.front());
  EXPECT_EQ(r.params.back(), track.params.back());
  EXPECT_EQ(r.times.front(), 0.0);
  EXPECT_EQ(r.times.back(), 12.0);
  // Resampling a 32-frame track to 32 frames returns it.
  const auto t32 = action_test::smooth_random_track(kinect, 32, rng);
  const auto r32 = resample_track(kinect, t32, 32);
  for (int k = 0; k < 32; ++k)
    EXPECT_LT((r32.params[static_cast<std::size_t>(k)] - t32.params[static_cast<std::size_t>(k)]).norm(), 1e-9) << k;
}

TEST(ActionResample, KnownInterpolationOnTheGroups) {
  const FishSkeleton fish;
  FishSkeleton::Params a = FishSkeleton::Params::Zero(), b = a;
  set_joint_twist(fish, b, 0, SE3d(SO3d::rot_z(pi / 2), Eigen::Vector3d(31, -62, 0)).log());
  for (int j = 1; j <= 19; ++j) b(FishSkeleton::dof_start(j)) = 0.31;
  b(FishSkeleton::dof_start(19)) = 3.0;  // joint 19: from 0.1 … across ±π below
  a(FishSkeleton::dof_start(19)) = -3.0;
  PoseTrack<FishSkeleton> t;
  t.push_back(a, 1.0, 0.0);
  t.push_back(b, 1.0, 31.0);
  const auto r = resample_track(fish, t, 32);
  for (int k = 0; k < 32; ++k) {
    const auto& p = r.params[static_cast<std::size_t>(k)];
    const SE3d base = base_transform(fish, p);
    // Paper's geodesic: rotation about z by (π/2)·k/31, translation linear (not a screw motion).
    EXPECT_TRUE(base.so3().is_approx(SO3d::rot_z(pi / 2 * k / 31.0), 1e-12)) << k;
    EXPECT_NEAR((base.translation() - Eigen::Vector3d(k, -2.0 * k, 0)).norm(), 0.0, 1e-9) << k;
    EXPECT_NEAR(p(FishSkeleton::dof_start(5)), 0.01 * k, 1e-12);
    // The shorter arc from −3 to 3 goes through ±π: 2π − 6 ≈ 0.283 rad in all.
    double expect = -3.0 - (2 * pi - 6.0) * k / 31.0;
    if (expect <= -pi) expect += 2 * pi;
    EXPECT_NEAR(p(FishSkeleton::dof_start(19)), expect, 1e-9) << k;
  }
  // Ball joints follow the SO(3) geodesic; irregular time stamps are honoured.
  const auto kinect = shipped("kinect_sdk20");
  const int elbow = kinect.find("elbow_left");
  RuntimeSkeleton<double>::Params ka = zero_params(kinect), kb = ka, kc = ka;
  const Eigen::Vector3d w1(0.3, -0.8, 0.5), w2(-1.0, 0.2, 0.7);
  kb.segment<3>(kinect.dof_start(elbow)) = w1;
  kc.segment<3>(kinect.dof_start(elbow)) = w2;
  PoseTrack<RuntimeSkeleton<double>> kt;
  kt.push_back(ka, 1.0, 0.0);
  kt.push_back(kb, 1.0, 1.0);
  kt.push_back(kc, 1.0, 10.0);
  const auto kr = resample_track(kinect, kt, 11);  // output times 0, 1, …, 10
  const SO3d rb = SO3d::exp(w1), rc = SO3d::exp(w2);
  for (int k = 1; k <= 10; ++k) {
    const SO3d got = SO3d::exp(Eigen::Vector3d(kr.params[static_cast<std::size_t>(k)].segment<3>(kinect.dof_start(elbow))));
    EXPECT_TRUE(got.is_approx(geodesic(rb, rc, (k - 1) / 9.0), 1e-12)) << k;
  }
}

// ---- invariance ----

TEST(ActionInvariance, LieFeaturesIgnoreAGlobalRigidMotionExceptBaseLocationAndOrientation) {
  Rng rng(5);
  auto check = [&](const auto& model) {
    using M = std::decay_t<decltype(model)>;
    const auto track = action_test::smooth_random_track(model, 23, rng);
    const SE3d a(SO3d::exp(Eigen::Vector3d(0.7, -1.9, 0.4)), Eigen::Vector3d(400, -250, 1800));
    ActionDescriptor<M> d(model);
    const Eigen::VectorXf f1 = d.compute(track, ActionFeatureKind::both);
    const Eigen::VectorXf f2 = d.compute(action_test::transformed(model, track, a), ActionFeatureKind::both);
    const int fd = d.lie_frame_dims();
    int changed = 0;
    for (int s = 0; s < 7; ++s)
      for (int half = 0; half < 2; ++half)
        for (int r = 0; r < fd; ++r) {
          const int i = s * 2 * fd + half * fd + r;
          const bool location_or_orientation = r >= 6 && r < 12;
          if (location_or_orientation) {
            changed += std::abs(f1(i) - f2(i)) > 1e-3f * (1.0f + std::abs(f1(i)));
            continue;
          }
          EXPECT_NEAR(f1(i), f2(i), 2e-4 * (1.0 + std::abs(f1(i)))) << "segment " << s << " row " << r;
        }
    EXPECT_GT(changed, 30);  // base location / orientation do see the motion
    // The joint positions (and so the joint descriptor) move with it.
    EXPECT_GT((f1.tail(d.joint_dims()) - f2.tail(d.joint_dims())).norm(), 100.0f);
  };
  check(FishSkeleton());
  check(shipped("kinect_sdk20"));
  check(HandSkeleton());

  // The fish compact form is invariant as a whole.
  const FishSkeleton fish;
  ActionDescriptorOptions o;
  o.compact = CompactLieForm::fish();
  ActionDescriptor<FishSkeleton> d(fish, o);
  const auto track = action_test::fish_track(fish, 50, 1, rng);
  const Eigen::VectorXf f1 = d.compute(track, ActionFeatureKind::lie);
  const Eigen::VectorXf f2 =
      d.compute(action_test::transformed(fish, track, SE3d(SO3d::rot_y(2.5), Eigen::Vector3d(3, 40, -900))), ActionFeatureKind::lie);
  EXPECT_LT((f1 - f2).cwiseAbs().maxCoeff(), 1e-5f);
}

TEST(ActionFeatures, PerFrameLayout) {
  // Two frames, base translating 2 mm along x per frame: the base twist is (0, 0, 0, 2, 0, 0) in
  // its own frame, the base location is the translation, each joint's relative twist its bone.
  const MouseSkeleton mouse;
  PoseTrack<MouseSkeleton> t;
  for (int k = 0; k < 7; ++k) {
    MouseSkeleton::Params p = MouseSkeleton::Params::Zero();
    set_joint_twist(mouse, p, 0, SE3d::translation_only(Eigen::Vector3d(2.0 * k, 0, 0)).log());
    t.push_back(p, 1.0, k);
  }
  ActionDescriptorOptions o;
  o.frames = 7;
  o.levels = {1};
  ActionDescriptor<MouseSkeleton> d(mouse, o);
  const Eigen::VectorXf v = d.compute(t, ActionFeatureKind::lie);
  const Eigen::MatrixXd& f = d.lie_frames();
  ASSERT_EQ(f.rows(), 60);
  for (int k = 0; k < 7; ++k) {
    EXPECT_NEAR(f(3, k), 2.0, 1e-12);
    EXPECT_NEAR(f(6, k), 2.0 * k, 1e-12);
    EXPECT_NEAR(f.col(k).segment<3>(9).norm(), 0.0, 1e-12);
    for (int j = 1; j < 5; ++j) {
      EXPECT_NEAR(f(12 * j + 4, k), mouse.offset(j).y(), 1e-12);       // relative twist ν = the bone
      EXPECT_NEAR(f(12 * j + 6 + 3, k), 2.0, 1e-12);                   // the joint also moves 2 mm along x
    }
  }
  EXPECT_NEAR(v(6), 6.0, 1e-5);                    // mean base x over the single segment
  EXPECT_NEAR(v(60 + 6), 2.0 * std::sqrt(4.0), 1e-5);  // std of 0, 2, …, 12
}

// ---- short sequences and missing joints ----

TEST(ActionSequences, SevenFramesWorkSixThrow) {
  const FishSkeleton fish;
  ActionDescriptorOptions o;
  o.compact = CompactLieForm::fish();
  ActionDescriptor<FishSkeleton> d(fish, o);
  Rng rng(9);
  const auto seven = action_test::fish_track(fish, 7, 0, rng);
  const Eigen::VectorXf v = d.compute(seven, ActionFeatureKind::both);
  EXPECT_TRUE(v.allFinite());
  auto six = seven;
  six.params.pop_back();
  six.scales.pop_back();
  six.times.pop_back();
  try {
    d.compute(six, ActionFeatureKind::lie);
    FAIL() << "6 frames accepted";
  } catch (const ActionSequenceError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("6 frames"), std::string::npos) << msg;
    EXPECT_NE(msg.find("at least 7"), std::string::npos) << msg;
  }
  // Invalid tracks are rejected with a clear error as well.
  auto bad = seven;
  bad.times[3] = bad.times[2];
  EXPECT_THROW(d.compute(bad, ActionFeatureKind::lie), ActionSequenceError);
  bad = seven;
  bad.params[2](4) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(d.compute(bad, ActionFeatureKind::lie), ActionSequenceError);
}

TEST(ActionSequences, MeasuredJointsAreFittedFirst) {
  // Exact FK measurements of a fish track: fitting recovers the poses, so the descriptors agree.
  const FishSkeleton fish;
  Rng rng(21);
  const auto track = action_test::fish_track(fish, 25, 1, rng);
  TrackFitReport rep;
  const auto fitted = fit_pose_track(fish, action_test::measure(fish, track), {}, &rep);
  ASSERT_EQ(fitted.size(), 25);
  EXPECT_LT(rep.max_rms_mm, 1e-4);
  EXPECT_NEAR(rep.scale, 1.0, 1e-7);
  ActionDescriptorOptions o;
  o.compact = CompactLieForm::fish();
  ActionDescriptor<FishSkeleton> d(fish, o);
  const Eigen::VectorXf a = d.compute(track, ActionFeatureKind::both), b = d.compute(fitted, ActionFeatureKind::both);
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-3f * (1.0f + a.cwiseAbs().maxCoeff()));
}

TEST(ActionSequences, MissingJointsAndFrames) {
  const auto kinect = shipped("kinect_sdk20");
  Rng rng(4);
  const auto track = action_test::smooth_random_track(kinect, 12, rng, 100.0);
  PoseSequence seq = action_test::measure(kinect, track);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // Left hand missing in frames 2–5, the right knee missing everywhere, frame 7 entirely missing,
  // frame 9 with only 4 of the 19 joints ever measured.
  const int hand = kinect.find("hand_left"), knee = kinect.find("knee_right");
  for (int f = 2; f <= 5; ++f) seq.frame(f).col(hand).setConstant(nan);
  for (int f = 0; f < seq.frames; ++f) seq.frame(f).col(knee).setConstant(nan);
  seq.frame(7).setConstant(nan);
  for (int j = 4; j < 20; ++j) seq.frame(9).col(j).setConstant(nan);
  TrackFitOptions<double> fo;
  fo.fit.max_iterations = 50;
  TrackFitReport rep;
  const auto fitted = fit_pose_track(kinect, seq, fo, &rep);
  EXPECT_EQ(rep.joints_measured, 19);
  EXPECT_EQ(rep.min_measured, 10);  // ⌈0.5 · 19⌉
  EXPECT_EQ(rep.dropped, (std::vector<int>{7, 9}));
  ASSERT_EQ(fitted.size(), 10);
  EXPECT_EQ(fitted.times[7], 8.0);  // the gap is kept in the time stamps
  EXPECT_LT(rep.mean_rms_mm, 1.0);
  ActionDescriptor<RuntimeSkeleton<double>> d(kinect);
  const Eigen::VectorXf v = d.compute(fitted, ActionFeatureKind::both);
  EXPECT_TRUE(v.allFinite());
  // The fitted, resampled joints follow the input closely (segment 1 means), except the joints
  // that are not determined while unmeasured (the left hand's wrist rotation, the right knee on
  // its hip–ankle circle).
  const Eigen::VectorXf truth = d.compute(track, ActionFeatureKind::joints);
  const Eigen::VectorXf got = v.tail(d.joint_dims());
  for (int j = 0; j < 20; ++j) {
    if (j == hand || j == knee) continue;
    EXPECT_LT((truth.segment<3>(3 * j) - got.segment<3>(3 * j)).norm(), 2.0f) << kinect.name(j);
  }

  // Too many unusable frames: a clear error.
  PoseSequence sparse = seq;
  for (int f = 0; f < 8; ++f) sparse.frame(f).setConstant(nan);
  const auto few = fit_pose_track(kinect, sparse, fo);
  EXPECT_LT(few.size(), 7);
  EXPECT_THROW(d.compute(few, ActionFeatureKind::lie), ActionSequenceError);
  // Nothing measured at all.
  PoseSequence none = seq;
  none.points.setConstant(nan);
  EXPECT_THROW(fit_pose_track(kinect, none, fo), ActionSequenceError);
  // Wrong joint count.
  EXPECT_THROW(fit_pose_track(kinect, PoseSequence::zeros(8, 15), fo), std::invalid_argument);
}

TEST(ActionSequences, DatasetOrderAndUnits) {
  const auto florence = shipped("florence3d15");
  // The file order (head first) differs from the skeleton's parents-first order.
  ASSERT_NE(florence.file_order()[0], 0);
  PoseSequence in = PoseSequence::zeros(2, 15);
  for (int j = 0; j < 15; ++j) in.frame(1).col(j) = Eigen::Vector3d(j, 2 * j, 3 * j) * 0.001;
  const auto out = sequence_in_model_order(in, florence.file_order(), 15, 1000.0);
  for (int j = 0; j < 15; ++j)
    EXPECT_NEAR((out.joint(1, florence.file_order()[static_cast<std::size_t>(j)]) - Eigen::Vector3d(j, 2 * j, 3 * j)).norm(), 0.0, 1e-12);
  // A subset mapping leaves the other joints missing.
  const std::vector<int> two{3, 5};
  const auto sub = sequence_in_model_order(PoseSequence::zeros(1, 2), two, 15);
  EXPECT_FALSE(sub.missing(0, 3));
  EXPECT_TRUE(sub.missing(0, 4));
  EXPECT_THROW(sequence_in_model_order(in, two, 15), std::invalid_argument);
}
