// Continuous labelling (continuous.hpp) and long synthetic recordings (fish_recording.hpp): window
// placement, bouts on hand-made probability sequences (threshold, minimum bout, stitching), the CSV
// formats, the recording generator, and a sliding-window run end to end.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "io/temp_dir.hpp"
#include "liex/action/continuous.hpp"
#include "liex/action/experiment.hpp"
#include "liex/action/fish_actions.hpp"
#include "liex/action/fish_recording.hpp"

using namespace liex;

namespace {

// Probabilities (3 classes × frames) with class `label[k]` at `p[k]` and the rest shared equally;
// label −1: uniform (1/3 each).
Eigen::MatrixXf probs(const std::vector<int>& label, float p = 0.8f) {
  Eigen::MatrixXf m(3, static_cast<Eigen::Index>(label.size()));
  for (std::size_t k = 0; k < label.size(); ++k) {
    const auto c = static_cast<Eigen::Index>(k);
    if (label[k] < 0) {
      m.col(c).setConstant(1.0f / 3.0f);
    } else {
      m.col(c).setConstant((1.0f - p) / 2.0f);
      m(label[k], c) = p;
    }
  }
  return m;
}

std::vector<int> run(std::initializer_list<std::pair<int, int>> parts) {  // (label, frames) runs
  std::vector<int> v;
  for (auto [l, n] : parts) v.insert(v.end(), static_cast<std::size_t>(n), l);
  return v;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace

TEST(Continuous, WindowsCoverEveryFrame) {
  EXPECT_EQ(window_starts(100, 32, 4).front(), 0);
  EXPECT_EQ(window_starts(100, 32, 4).back(), 68);  // 0, 4, …, 68 = 100 − 32
  EXPECT_EQ(window_starts(101, 32, 4).back(), 69);  // the extra window ending at the last frame
  EXPECT_EQ(window_starts(20, 32, 4), std::vector<int>{0});
  EXPECT_TRUE(window_starts(0, 32, 4).empty());
  EXPECT_THROW(window_starts(10, 0, 4), std::invalid_argument);
}

TEST(Continuous, ThresholdMakesFramesUnlabelled) {
  const Eigen::MatrixXf p = probs(run({{0, 10}, {1, 10}}), 0.5f);
  BoutOptions o;
  o.min_bout = 1;
  o.stitch_gap = 0;
  o.threshold = 0.6f;
  EXPECT_TRUE(extract_bouts(p, o).empty());
  o.threshold = 0.5f;
  const auto b = extract_bouts(p, o);
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[0].start_frame, 0);
  EXPECT_EQ(b[0].end_frame, 9);
  EXPECT_EQ(b[1].label, 1);
  EXPECT_EQ(b[1].start_frame, 10);
  EXPECT_EQ(b[1].end_frame, 19);
  EXPECT_NEAR(b[1].mean_probability, 0.5, 1e-6);
}

TEST(Continuous, MinimumBoutLengthDropsShortBouts) {
  const Eigen::MatrixXf p = probs(run({{0, 12}, {1, 3}, {-1, 6}, {2, 5}}));
  BoutOptions o;
  o.stitch_gap = 0;
  o.min_bout = 5;
  const auto b = extract_bouts(p, o);
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[0].label, 0);
  EXPECT_EQ(b[1].label, 2);
  EXPECT_EQ(b[1].start_frame, 21);
  EXPECT_EQ(b[1].end_frame, 25);
  const auto l = bouts_to_frame_labels(b, static_cast<int>(p.cols()));
  EXPECT_EQ(l[12], -1);  // the dropped 3-frame bout
  EXPECT_EQ(l[20], -1);
  EXPECT_EQ(l[21], 2);
}

TEST(Continuous, StitchingMergesAcrossShortGapsAndFlicker) {
  // A 0-bout interrupted by 2 unlabelled frames, then by a 2-frame flicker of class 1, then a long gap.
  const Eigen::MatrixXf p = probs(run({{0, 10}, {-1, 2}, {0, 6}, {1, 2}, {0, 8}, {-1, 10}, {0, 6}}));
  BoutOptions o;
  o.min_bout = 3;
  o.stitch_gap = 3;
  const auto b = extract_bouts(p, o);
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[0].label, 0);
  EXPECT_EQ(b[0].start_frame, 0);
  EXPECT_EQ(b[0].end_frame, 27);  // 10 + 2 + 6 + 2 + 8 − 1: both gaps absorbed
  // Mean over the bout's frames of class 0's probability, gap frames included.
  const double expect = (24 * 0.8 + 2 * (1.0 / 3.0) + 2 * 0.1) / 28.0;
  EXPECT_NEAR(b[0].mean_probability, expect, 1e-5);
  EXPECT_EQ(b[1].start_frame, 38);  // 10 frames apart: not stitched
  o.stitch_gap = 1;
  EXPECT_EQ(extract_bouts(p, o).size(), 4u);  // 0 | 0 | 0 | 0: the 2-frame gaps stay, the flicker is too short
}

TEST(Continuous, CsvFormats) {
  liex_test::TempDir dir;
  const std::vector<std::string> classes{"scoot", "J-turn", "C-turn"};
  const Eigen::MatrixXf p = probs(run({{0, 6}, {-1, 2}, {2, 6}}));
  BoutOptions o;
  o.stitch_gap = 0;
  const auto b = extract_bouts(p, o);
  write_bouts_csv(dir.path() / "bouts.csv", b, classes);
  EXPECT_EQ(slurp(dir.path() / "bouts.csv"),
            "start_frame,end_frame,label,mean_probability\n0,5,scoot,0.8000\n8,13,C-turn,0.8000\n");
  const auto labels = bouts_to_frame_labels(b, static_cast<int>(p.cols()));
  const std::vector<int> truth = run({{0, 7}, {2, 7}});
  write_frame_labels_csv(dir.path() / "frames.csv", labels, p, classes, &truth);
  const std::string text = slurp(dir.path() / "frames.csv");
  EXPECT_EQ(text.substr(0, text.find('\n')), "frame,label,probability,truth");
  EXPECT_NE(text.find("\n0,scoot,0.8000,scoot\n"), std::string::npos);
  EXPECT_NE(text.find("\n6,none,0.3333,scoot\n"), std::string::npos);
  EXPECT_NE(text.find("\n13,C-turn,0.8000,C-turn\n"), std::string::npos);
  write_frame_labels_csv(dir.path() / "plain.csv", labels, p, classes);
  EXPECT_EQ(slurp(dir.path() / "plain.csv").substr(0, 24), "frame,label,probability\n");
  EXPECT_THROW(write_bouts_csv(dir.path() / "no_such_dir" / "b.csv", b, classes), std::runtime_error);
}

TEST(Continuous, FrameMetricsCountUnlabelledAsErrors) {
  const ActionMetrics m = frame_metrics({0, 0, 1, 1}, {0, -1, 1, 0}, {"a", "b"});
  EXPECT_DOUBLE_EQ(m.accuracy, 0.5);
  EXPECT_EQ(m.classes.back(), "none");
  EXPECT_DOUBLE_EQ(m.per_class[1].recall, 0.5);
}

TEST(FishRecording, LabelsSegmentsAndSmoothTransitions) {
  FishRecordingOptions o;
  o.frames = 600;
  o.noisy = false;
  const FishRecording r = generate_fish_recording(o);
  ASSERT_EQ(r.track.size(), 600);
  ASSERT_EQ(r.labels.size(), 600u);
  int next = 0;
  for (const auto& s : r.segments) {
    EXPECT_EQ(s.start, next);
    next += s.frames;
    for (int k = s.start; k < s.start + s.frames; ++k) EXPECT_EQ(r.labels[static_cast<std::size_t>(k)], static_cast<int>(s.action));
  }
  EXPECT_EQ(next, 600);
  EXPECT_GT(r.segments.size(), 5u);
  // Smooth transitions: at every boundary the change of each spine yaw and of the head position
  // from one frame to the next is no larger than the largest change inside the recording's segments
  // would make plausible (bounded: no jumps).
  const FishSkeleton fish;
  for (std::size_t s = 1; s < r.segments.size(); ++s) {
    const auto b = static_cast<std::size_t>(r.segments[s].start);
    const auto& p0 = r.truth.params[b - 1];
    const auto& p1 = r.truth.params[b];
    for (int j = 1; j <= fish_spine_joints; ++j)
      EXPECT_LT(std::abs(p1(FishSkeleton::dof_start(j)) - p0(FishSkeleton::dof_start(j))), 0.3) << "boundary " << b;
    EXPECT_LT((base_transform(fish, p1).translation() - base_transform(fish, p0).translation()).norm(), 5.0);
  }
  // Deterministic.
  const FishRecording again = generate_fish_recording(o);
  EXPECT_TRUE(again.truth.params.back() == r.truth.params.back());
}

TEST(FishRecording, SlidingWindowLabellingEndToEnd) {
  FishActionOptions fo;
  fo.n_train = 90;
  fo.n_test = 0;
  fo.max_frames = 48;
  const FishActionSet set = generate_fish_actions(fo);
  const FishSkeleton fish;
  ActionExtractionOptions<double> xo;
  xo.descriptor.compact = CompactLieForm::fish();
  const ActionFeatureSet train = extract_action_features(
      fish, set.samples, [&](int i) { return set.tracks[static_cast<std::size_t>(i)]; }, ActionFeatureKind::lie, xo);
  ActionClassifierParams cp;
  cp.trees = 8;
  cp.max_depth = 10;
  cp.min_samples = 2;
  const ActionClassifier clf = ActionClassifier::train(train.features, train.labels, train.classes, cp);

  FishRecordingOptions ro;
  ro.frames = 400;
  const FishRecording rec = generate_fish_recording(ro);
  SlidingWindowOptions wo;
  wo.descriptor = xo.descriptor;
  wo.threads = 1;
  const Eigen::MatrixXf p = label_frames(fish, rec.track, clf, wo);
  ASSERT_EQ(p.rows(), 9);
  ASSERT_EQ(p.cols(), 400);
  for (Eigen::Index f = 0; f < p.cols(); ++f) EXPECT_NEAR(p.col(f).sum(), 1.0f, 1e-4f);
  wo.threads = 3;
  EXPECT_TRUE(p.isApprox(label_frames(fish, rec.track, clf, wo)));  // thread-count independent
  const ActionMetrics m = frame_metrics(rec.labels, threshold_labels(p, 0.0f), train.classes);
  std::printf("[ fish     ] 400-frame recording, 8 trees: frame accuracy %.3f\n", m.accuracy);
  EXPECT_GT(m.accuracy, 0.25);  // chance: 1/9
  // Wrong descriptor layout → clear error.
  SlidingWindowOptions bad = wo;
  bad.kind = ActionFeatureKind::joints;
  EXPECT_THROW(label_frames(fish, rec.track, clf, bad), std::invalid_argument);
}
