// The full-pipeline mode of the synthetic fish actions (fish_pipeline.hpp): the hook renders every
// frame and estimates / tracks it with a tiny fish estimator trained here; tracks of the right
// length with finite poses near the truth, identical results for 1 and 2 threads, frames without
// the fish in view held and counted, and clear errors for unusable model files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "liex/action/fish_pipeline.hpp"
#include "liex/pipeline/presets.hpp"
#include "liex/pipeline/train.hpp"

#include "estimation/rendered_set.hpp"
#include "estimation/tiny_model.hpp"

using namespace liex;

namespace {

// A tiny fish estimator (seconds): 40 sampled fish rendered with the fish set-up, K = 3, C = 1,
// 2 trees of depth 8 per stage, the fish preset's view and patch sizes.
const FishEstimator& tiny_fish_estimator() {
  static const FishEstimator estimator = [] {
    const FishSkeleton model;
    pipeline::PipelineConfig c = pipeline::make_config(render::Species::fish, pipeline::Preset::quick);
    const auto setup = render::setups::fish();
    const auto poses = pipeline::poses_from_sampler(setup, 40, 11);
    pipeline::DatasetOptions d;
    d.seed = 12;
    d.threads = 2;
    const auto train = pipeline::render_dataset(model, setup, poses, c.view, d);
    auto& t = c.training;
    t.initial_poses = 3;
    t.cascade.rounds = 1;
    for (auto* f : {&t.cascade_forest, &t.metric_forest}) {
      f->trees = 2;
      f->tree.max_depth = 8;
      f->tree.candidate_features = 20;
      f->tree.candidate_thresholds = 6;
    }
    t.metric.perturbations_per_image = 4;
    // The paper's wide perturbations: the fish preset's small ones (docs/pipeline-results.md session 14)
    // assume candidates within about a millimetre of the truth, which this one-round cascade of
    // two depth-8 trees does not give (mean error below: 12.54 mm with them, 11.76 mm with these).
    t.metric.perturbation = PerturbationOptions{};
    t.metric_outputs_per_image = 2;
    t.threads = 2;
    c.estimator.candidates = 4;
    return pipeline::train_lie_x(model, train, t, c.estimator);
  }();
  return estimator;
}

FishActionOptions small_set(int threads) {
  FishActionOptions o;
  o.seed = 5;
  o.n_train = 3;
  o.n_test = 2;
  o.max_frames = 10;
  o.pin_extremes = false;
  o.threads = threads;
  return o;
}

void expect_identical(const FishActionSet& a, const FishActionSet& b) {
  ASSERT_EQ(a.tracks.size(), b.tracks.size());
  for (std::size_t i = 0; i < a.tracks.size(); ++i) {
    ASSERT_EQ(a.tracks[i].size(), b.tracks[i].size());
    for (std::size_t k = 0; k < a.tracks[i].params.size(); ++k) {
      EXPECT_TRUE(a.tracks[i].params[k] == b.tracks[i].params[k]) << "sequence " << i << " frame " << k;
      EXPECT_EQ(a.tracks[i].scales[k], b.tracks[i].scales[k]);
    }
  }
}

std::filesystem::path temp_file(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("liex_fish_pipeline_" + name);
}

template <class Fn>
std::string error_of(Fn&& fn) {
  try {
    fn();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(FishPipeline, EstimatedTracksHaveTheTruthsLengthFinitePosesAndLieNearIt) {
  auto log = std::make_shared<FishPipelineLog>();
  FishActionOptions o = small_set(2);
  o.estimate = make_fish_pipeline_estimate(tiny_fish_estimator(), {}, log);
  const FishActionSet set = generate_fish_actions(o);
  ASSERT_EQ(set.tracks.size(), 5u);
  const FishSkeleton model;
  const auto& init = tiny_fish_estimator().options().initial;
  int frames = 0, scale_frames = 0;
  double scale_error = 0;
  FishTrackError total;
  for (std::size_t i = 0; i < set.tracks.size(); ++i) {
    const auto& t = set.tracks[i];
    ASSERT_EQ(t.size(), set.truth[i].size());
    EXPECT_NO_THROW(validate_track(model, t));
    EXPECT_EQ(t.times, set.truth[i].times);
    // The chosen candidate's scale is never refined: the fish preset draws it from ŝ·U[0.95, 1.05]
    // around each frame's area estimate ŝ (the seven fish differ by ±12 %, so a range around the
    // model's scale would miss some). A fish pitched by θ (dive, surface) shows only cos θ of its
    // area, so ŝ is then low by 1 − √cos θ (13 % at 41°); level fish are within a few per cent.
    ASSERT_GT(init.area_scale, 0.0);
    ASSERT_EQ(t.scales.size(), set.truth[i].scales.size());
    for (std::size_t k = 0; k < t.scales.size(); ++k) {
      const double ratio = t.scales[k] / set.truth[i].scales[k];
      EXPECT_NEAR(ratio, 1.0, 0.2) << "sequence " << i << " frame " << k;
      scale_error += std::abs(ratio - 1.0);
      ++scale_frames;
    }
    frames += t.size();
    const FishTrackError e = fish_track_error(set.truth[i], t);
    total.sum_mm += e.sum_mm;
    total.frames += e.frames;
    const auto rec = log->find(set.estimate_seeds[i]);
    ASSERT_TRUE(rec.has_value());
    EXPECT_EQ(rec->frames, t.size());
  }
  EXPECT_LT(scale_error / scale_frames, 0.06);  // 0.033 when written
  const FishPipelineTotals totals = log->totals();
  EXPECT_EQ(totals.sequences, 5);
  EXPECT_EQ(totals.frames, frames);
  EXPECT_EQ(totals.held(), 0);  // the fish stay in view over ≤ 10 frames
  const FishPipelineSummary sum = summarise_fish_tracks(set, log.get());
  EXPECT_EQ(sum.all.frames, frames);
  EXPECT_DOUBLE_EQ(sum.all.mean_mm(), total.mean_mm());
  EXPECT_EQ(sum.estimated.frames, frames);
  EXPECT_EQ(sum.train.frames + sum.test.frames, frames);
  ASSERT_FALSE(sum.by_fish.empty());
  // A tiny estimator, but its poses are where the fish is: well under a body length (30 mm) from the
  // truth. A wrong tank ↔ camera conversion would put them ≈ 800 mm off.
  std::printf("tiny fish estimator on the generated actions: mean joint error %.3f mm\n", total.mean_mm());
  EXPECT_LT(total.mean_mm(), 12.0);
  EXPECT_GT(total.mean_mm(), 0.0);
}

TEST(FishPipeline, SameResultsForOneAndTwoThreadsInBothModes) {
  for (FishPipelineMode mode : {FishPipelineMode::estimate, FishPipelineMode::track}) {
    FishPipelineOptions po;
    po.mode = mode;
    po.tracker.particles = 16;
    FishActionOptions o = small_set(1);
    o.estimate = make_fish_pipeline_estimate(tiny_fish_estimator(), po);
    const FishActionSet one = generate_fish_actions(o);
    o = small_set(2);
    o.estimate = make_fish_pipeline_estimate(tiny_fish_estimator(), po);
    const FishActionSet two = generate_fish_actions(o);
    SCOPED_TRACE(fish_pipeline_mode_name(mode));
    expect_identical(one, two);
    for (const auto& t : one.tracks) EXPECT_NO_THROW(validate_track(FishSkeleton(), t));
  }
}

TEST(FishPipeline, FramesWithoutTheFishInViewAreHeldAndCounted) {
  FishActionOptions o = small_set(1);
  o.n_train = 1;
  o.n_test = 0;
  const FishActionSet clean = generate_fish_actions(o);
  ASSERT_EQ(clean.truth.size(), 1u);
  const FishSkeleton model;
  PoseTrack<FishSkeleton> truth = clean.truth[0];
  ASSERT_GE(truth.size(), 6);
  // Frames 0 and 3-4 far outside the 1024² view (x = +500 mm at ≈ 400 mm depth).
  for (int f : {0, 3, 4}) {
    auto& p = truth.params[static_cast<std::size_t>(f)];
    SE3d g = base_transform(model, p);
    g.translation().x() += 500.0;
    set_base_transform(model, p, g);
  }
  auto log = std::make_shared<FishPipelineLog>();
  const auto hook = make_fish_pipeline_estimate(tiny_fish_estimator(), {}, log);
  const PoseTrack<FishSkeleton> est = hook(truth, 77);
  ASSERT_EQ(est.size(), truth.size());
  const auto rec = log->find(77);
  ASSERT_TRUE(rec.has_value());
  EXPECT_EQ(rec->not_visible, 3);
  EXPECT_EQ(rec->failed, 0);
  EXPECT_EQ(log->totals().sequences_with_held_frames, 1);
  std::vector<std::uint8_t> held(static_cast<std::size_t>(truth.size()), 0);
  held[0] = held[3] = held[4] = 1;
  EXPECT_EQ(rec->held_frames, held);
  EXPECT_TRUE(est.params[0] == est.params[1]);  // leading frame: the first estimate
  EXPECT_TRUE(est.params[3] == est.params[2]);  // held
  EXPECT_TRUE(est.params[4] == est.params[2]);
  EXPECT_FALSE(est.params[5] == est.params[2]);

  // Never in view: an error naming the sequence's seed.
  for (auto& p : truth.params) {
    SE3d g = base_transform(model, p);
    g.translation().x() = 900.0;
    set_base_transform(model, p, g);
  }
  const std::string msg = error_of([&] { (void)hook(truth, 78); });
  EXPECT_NE(msg.find("seed 78"), std::string::npos) << msg;
  EXPECT_NE(msg.find("no frame gave an estimate"), std::string::npos) << msg;
}

TEST(FishPipeline, UnreadableOrWrongModelFilesGiveClearErrors) {
  const auto missing = temp_file("missing.liexmodel");
  std::filesystem::remove(missing);
  std::string msg = error_of([&] { (void)load_fish_estimator(missing); });
  EXPECT_NE(msg.find(missing.string()), std::string::npos) << msg;

  const auto garbage = temp_file("garbage.liexmodel");
  {
    std::ofstream f(garbage, std::ios::binary);
    f << "this is not a model file";
  }
  msg = error_of([&] { (void)load_fish_estimator(garbage); });
  EXPECT_NE(msg.find(garbage.string()), std::string::npos) << msg;

  // A mouse estimator is refused, naming both skeletons.
  const liex_test::TinyModel mouse;
  const auto set = liex_test::render_set(mouse, render::Species::mouse, 30, 3, liex_test::tiny_mouse_view());
  const auto mouse_file = temp_file("mouse.liexmodel");
  save_estimator(mouse_file, liex_test::train_tiny_estimator(mouse, set));
  msg = error_of([&] { (void)load_fish_estimator(mouse_file); });
  EXPECT_NE(msg.find(mouse_file.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("'mouse'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("fish"), std::string::npos) << msg;

  // A fish cascade alone is not an estimator.
  const auto cascade_file = temp_file("cascade.liexmodel");
  save_cascade(cascade_file, FishSkeleton{}, tiny_fish_estimator().cascade());
  msg = error_of([&] { (void)load_fish_estimator(cascade_file); });
  EXPECT_NE(msg.find("'cascade'"), std::string::npos) << msg;

  // A saved fish estimator loads and gives the same hook results as the original.
  const auto fish_file = temp_file("fish.liexmodel");
  save_estimator(fish_file, tiny_fish_estimator());
  const FishEstimator loaded = load_fish_estimator(fish_file);
  FishActionOptions o = small_set(2);
  o.n_train = 1;
  o.n_test = 1;
  o.estimate = make_fish_pipeline_estimate(tiny_fish_estimator());
  const FishActionSet a = generate_fish_actions(o);
  o.estimate = make_fish_pipeline_estimate(loaded);
  const FishActionSet b = generate_fish_actions(o);
  expect_identical(a, b);
  for (const auto& p : {garbage, mouse_file, cascade_file, fish_file}) std::filesystem::remove(p);
}

TEST(FishPipeline, ScaleRangeCheckNamesTheFishOutsideTheCandidatesRange) {
  // The default initial-pose range U[0.9, 1.1]: fish 2 (0.88) and fish 3 (1.12) lie outside.
  const auto out = fish_outside_scale_range(0.9, 1.1);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].id, 2);
  EXPECT_EQ(out[1].id, 3);
  EXPECT_TRUE(fish_outside_scale_range(0.85, 1.15).empty());
  EXPECT_THROW(parse_fish_pipeline_mode("render"), std::invalid_argument);
  EXPECT_EQ(parse_fish_pipeline_mode("track"), FishPipelineMode::track);
}
