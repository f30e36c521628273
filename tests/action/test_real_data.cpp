// The public datasets (skipped when ../shared/data is absent): the converters' sequence counts and
// the end-to-end accuracy of R_a on a subject-disjoint half split (subjects 1, 3, 5, 7, 9 train).
//
// Lower bounds. Measured with the default pipeline (docs/actions.md: 50 trees, R_a seeds 1–5):
// Florence3D Lie 80.2–81.1 %, joints 72.6–80.2 %; UTKinect (all 199) Lie 90.9–96.0 %, joints
// 78.8–89.9 %. The tests use 30 trees and a cheaper fit (so that they stay well under a minute of
// CPU with sanitizers), measured at 80.2 % / 74.5 % and 90.9 % / 82.8 %, and assert bounds about ten
// points below (and below the lowest seed above), far above chance (11 % and 10 %): they catch a
// broken feature, fit or split without depending on the forest's luck. Everything is deterministic
// (seeded forest, deterministic fitting), so a given build gives the same numbers every run.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <set>

#include "common/test_data.hpp"
#include "io/temp_dir.hpp"
#include "liex/action.hpp"
#include "liex/kinematics/skeleton_json.hpp"

using namespace liex;

namespace {

struct SplitResult {
  double lie = 0.0, joints = 0.0;
  int train = 0, test = 0, skipped = 0;
};

SplitResult evaluate(const DatasetConversion& c, const std::string& skeleton, int fit_iterations, int min_frames) {
  const auto model = load_skeleton<double>(liex_test::skeleton_dir() / (skeleton + ".json"));
  std::vector<ActionSample> samples;
  for (const auto& e : c.entries) samples.push_back({e.sequence, e.label, e.subject});
  ActionExtractionOptions<double> xo;
  xo.fit.fit.max_iterations = fit_iterations;
  xo.fit.common_scale = false;
  xo.descriptor.min_frames = min_frames;
  std::vector<SkippedSequence> skipped;
  const auto t0 = std::chrono::steady_clock::now();
  const auto set = extract_action_features(
      model, samples,
      [&](int i) {
        return sequence_in_model_order(read_pose_sequence(c.entries[static_cast<std::size_t>(i)].path), model.file_order(),
                                       model.num_joints());
      },
      ActionFeatureKind::both, xo, &skipped);
  const auto t1 = std::chrono::steady_clock::now();
  const auto [train, test] = split_by_subject(set, {"1", "3", "5", "7", "9"});
  const ActionDescriptor<RuntimeSkeleton<double>> d(model, xo.descriptor);
  ActionClassifierParams p;
  p.trees = 30;
  SplitResult r;
  r.train = train.size();
  r.test = test.size();
  r.skipped = static_cast<int>(skipped.size());
  r.lie = train_and_evaluate(train.rows(0, d.lie_dims()), test.rows(0, d.lie_dims()), p).metrics.accuracy;
  r.joints = train_and_evaluate(train.rows(d.lie_dims(), d.joint_dims()), test.rows(d.lie_dims(), d.joint_dims()), p)
                 .metrics.accuracy;
  std::printf("%s: descriptors %.1f s; train %d, test %d, skipped %d; accuracy Lie %.2f%%, joints %.2f%%\n",
              c.dataset.c_str(), std::chrono::duration<double>(t1 - t0).count(), r.train, r.test, r.skipped,
              100 * r.lie, 100 * r.joints);
  return r;
}

}  // namespace

TEST(ActionRealData, Florence3D) {
  LIEX_REQUIRE_DATA("florence3d/Florence_dataset_WorldCoordinates.txt");
  liex_test::TempDir out;
  const auto c = convert_florence3d(liex_test::data_dir() / "florence3d", out.path());
  EXPECT_EQ(c.entries.size(), 215u);
  EXPECT_EQ(c.subjects.size(), 10u);
  EXPECT_EQ(c.classes.size(), 9u);
  EXPECT_EQ(c.frames, 4016);
  EXPECT_TRUE(c.warnings.empty());
  const auto manifest = read_action_manifest(c.manifest);
  ASSERT_EQ(manifest.size(), 215u);
  int shortest = 1 << 30;
  for (const auto& e : manifest) shortest = std::min(shortest, read_pose_sequence(e.path, 15).frames);
  EXPECT_EQ(shortest, 8);

  const SplitResult r = evaluate(c, "florence3d15", 10, 7);
  EXPECT_EQ(r.train + r.test, 215);
  EXPECT_EQ(r.skipped, 0);
  EXPECT_GE(r.lie, 0.70);
  EXPECT_GE(r.joints, 0.62);
}

TEST(ActionRealData, UTKinect) {
  LIEX_REQUIRE_DATA("utkinect/actionLabel.txt");
  liex_test::TempDir out;
  const auto c = convert_utkinect(liex_test::data_dir() / "utkinect", out.path());
  // 10 subjects × 2 sessions × 10 actions, less the NaN segment (s10_e02 carry).
  EXPECT_EQ(c.entries.size(), 199u);
  EXPECT_EQ(c.subjects.size(), 10u);
  EXPECT_EQ(c.classes.size(), 10u);
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_NE(c.warnings[0].find("s10_e02 carry"), std::string::npos) << c.warnings[0];
  std::set<std::string> names;
  for (const auto& e : c.entries) names.insert(e.sequence);
  EXPECT_EQ(names.size(), 199u);
  EXPECT_EQ(names.count("sequences/s10_e02_carry.txt"), 0u);
  EXPECT_EQ(c.frames, 6053);  // de-duplicated frame ids inside the labelled segments

  // All 199 segments (the shortest has 5 frames after de-duplication: min_frames 5 here).
  const SplitResult r = evaluate(c, "kinect_sdk20", 5, 5);
  EXPECT_EQ(r.train, 100);
  EXPECT_EQ(r.test, 99);
  EXPECT_GE(r.lie, 0.80);
  EXPECT_GE(r.joints, 0.70);
}
