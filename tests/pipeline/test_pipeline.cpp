// The species pipelines' library parts: rendered data sets, Lie-X training (both metric recipes),
// evaluation, presets and their overrides.
#include <gtest/gtest.h>

#include <cmath>

#include <liex/estimation/serialize.hpp>
#include <liex/pipeline/evaluation.hpp>
#include <liex/pipeline/presets.hpp>
#include <liex/skeletons/mouse.hpp>

#include "common/test_data.hpp"

namespace {

namespace lp = liex::pipeline;
using Model = liex::MouseSkeleton;

lp::PipelineConfig tiny_config() {
  auto c = lp::make_config(liex::render::Species::mouse, lp::Preset::quick);
  c.training.initial_poses = 3;
  c.training.cascade.rounds = 2;
  c.training.cascade_forest.trees = 2;
  c.training.cascade_forest.tree.max_depth = 8;
  c.training.cascade_forest.tree.candidate_features = 40;
  c.training.metric_forest.trees = 3;
  c.training.metric_forest.tree.max_depth = 8;
  c.training.metric_forest.tree.candidate_features = 60;
  c.training.metric_outputs_per_image = 3;
  c.estimator.candidates = 6;
  return c;
}

lp::RenderedDataset<Model> sampled_set(const lp::PipelineConfig& c, int frames, std::uint64_t seed, int threads) {
  const auto setup = liex::render::setups::mouse();
  lp::DatasetOptions o;
  o.seed = seed;
  o.threads = threads;
  o.keep_full_frames = 2;
  return lp::render_dataset(Model{}, setup, lp::poses_from_sampler(setup, frames, seed), c.view, o);
}

TEST(PipelineDataset, RenderingIsIndependentOfTheThreadCount) {
  const auto c = tiny_config();
  const auto one = sampled_set(c, 12, 5, 1), two = sampled_set(c, 12, 5, 2);
  ASSERT_EQ(one.size(), 12);
  ASSERT_EQ(two.size(), 12);
  EXPECT_EQ(one.full_frames.size(), 2u);
  for (int f = 0; f < one.size(); ++f) {
    const auto& a = *one.examples[static_cast<std::size_t>(f)].view.depth;
    const auto& b = *two.examples[static_cast<std::size_t>(f)].view.depth;
    ASSERT_EQ(a.width(), b.width());
    ASSERT_EQ(a.height(), b.height());
    for (int v = 0; v < a.height(); ++v)
      for (int u = 0; u < a.width(); ++u) ASSERT_EQ(a(u, v), b(u, v)) << "frame " << f;
    EXPECT_EQ(one.starts[static_cast<std::size_t>(f)], two.starts[static_cast<std::size_t>(f)]);
    // Views point at the data set's own crops, and the start lies near the true pose.
    EXPECT_EQ(one.examples[static_cast<std::size_t>(f)].view.depth, &one.crops[static_cast<std::size_t>(f)]);
    EXPECT_LT((one.starts[static_cast<std::size_t>(f)] - one.examples[static_cast<std::size_t>(f)].truth[2].translation()).norm(), 40.0);
  }
}

TEST(PipelineDataset, RealMouseFramesAreFittedStridedAndCapped) {
  LIEX_REQUIRE_DATA("bii/mouse/S3.txt");
  const Model model;
  const auto poses = lp::poses_from_files(liex::render::Species::mouse, model, {liex_test::data_dir() / "bii/mouse/S3.txt"},
                                          {}, 50, 20);
  ASSERT_EQ(poses.samples.size(), 20u);  // 2071 frames / 50 = 42 kept, capped to 20 spread over the file
  EXPECT_EQ(poses.origin.front(), "S3.txt:0");
  EXPECT_NE(poses.origin.back(), "S3.txt:950");  // spread, not the first 20
  for (const auto& s : poses.samples) {
    EXPECT_GT(s.scale, 0.6);
    EXPECT_LT(s.scale, 1.5);
    EXPECT_GT(s.position(0).z(), 700.0);  // in front of the camera (liex coordinates)
  }
  EXPECT_THROW(lp::poses_from_files(liex::render::Species::mouse, model, {"/nonexistent/S9.txt"}, {}, 1, 0),
               std::runtime_error);
}

TEST(PipelineTraining, LieXBeatsItsSingleInitialPoseAblationAndReportsAgreement) {
  const auto c = tiny_config();
  const Model model;
  const auto train = sampled_set(c, 160, 11, 0);
  const auto test = sampled_set(c, 24, 12, 0);
  for (int folds : {0, 2}) {
    auto cfg = c;
    cfg.training.metric_folds = folds;
    lp::TrainingReport rep;
    auto estimator = lp::train_lie_x(model, train, cfg.training, cfg.estimator, &rep);
    EXPECT_EQ(rep.cascade_images, folds ? 160 : 160 - static_cast<int>(cfg.training.metric_holdout * 160));
    EXPECT_EQ(estimator.cascade().stages().size(), 4u * 2u);
    auto single = cfg.estimator;
    single.candidates = 1;
    lp::MetricAgreement agreement;
    const auto r1 = lp::run_lie_x("single", estimator, single, test, 3, {});
    const auto rk = lp::run_lie_x("liex", estimator, cfg.estimator, test, 3, {}, &agreement);
    EXPECT_EQ(rk.errors.frames, 24);
    EXPECT_TRUE(std::isfinite(rk.errors.mean_joint_error_mm));
    EXPECT_LT(rk.errors.mean_joint_error_mm, r1.errors.mean_joint_error_mm) << "folds " << folds;
    EXPECT_EQ(agreement.candidates, 24 * 6);
    EXPECT_GT(agreement.spearman, 0.0);
    EXPECT_LE(agreement.oracle_error_mm, rk.errors.mean_joint_error_mm);
    EXPECT_GT(rk.nodes_per_frame, r1.nodes_per_frame);
    // Same seed → same predictions.
    const auto again = lp::run_lie_x("liex", estimator, cfg.estimator, test, 3, {});
    EXPECT_EQ(again.predictions.points, rk.predictions.points);
  }
}

TEST(PipelineTraining, RetrainMetricReproducesTheTrainedEstimator) {
  auto c = tiny_config();
  c.training.scale_from_area = true;  // the retraining must start from the trained model's calibration
  const Model model;
  const auto train = sampled_set(c, 60, 21, 0);
  const auto trained = lp::train_lie_x(model, train, c.training, c.estimator);
  ASSERT_GT(trained.options().initial.area_scale, 0.0);
  lp::TrainingReport rep;
  const auto again = lp::retrain_metric(model, train, trained, c.training, &rep);
  EXPECT_EQ(liex::encode_estimator(again), liex::encode_estimator(trained));
  EXPECT_EQ(rep.cascade_images, 60 - static_cast<int>(c.training.metric_holdout * 60));
  EXPECT_EQ(rep.metric_samples, 60 * c.training.metric.perturbations_per_image +
                                    (60 - rep.cascade_images) * c.training.metric_outputs_per_image);
  // Other metric options: a new metric, the same cascade.
  auto other = c.training;
  other.metric.perturbation.translation_mm = 3.0;
  const auto changed = lp::retrain_metric(model, train, trained, other);
  EXPECT_EQ(liex::encode_cascade(model, changed.cascade()), liex::encode_cascade(model, trained.cascade()));
  EXPECT_NE(liex::encode_metric(model, changed.metric()), liex::encode_metric(model, trained.metric()));
  auto folds = c.training;
  folds.metric_folds = 2;
  EXPECT_THROW(lp::retrain_metric(model, train, trained, folds), std::invalid_argument);
  EXPECT_THROW(lp::retrain_metric(model, lp::RenderedDataset<Model>{}, trained, c.training), std::invalid_argument);
}

TEST(PipelineTraining, HeadTailCheckTrainsWithTheEstimatorAndRetrainsIdentically) {
  auto c = tiny_config();
  c.training.head_tail_check = true;
  c.training.head_tail.pairs_per_image = 2;
  c.training.head_tail_forest.trees = 2;
  c.training.head_tail_forest.tree.max_depth = 6;
  c.training.head_tail_forest.tree.candidate_features = 20;
  const Model model;
  const auto train = sampled_set(c, 60, 21, 0);
  lp::TrainingReport rep;
  const auto trained = lp::train_lie_x(model, train, c.training, c.estimator, &rep);
  ASSERT_TRUE(trained.head_tail_check());
  EXPECT_GT(trained.head_tail_check()->reversed_error_mm(), 10.0f);
  // The check leaves the cascade and the metric as they are without it.
  auto plain_options = c.training;
  plain_options.head_tail_check = false;
  const auto plain = lp::train_lie_x(model, train, plain_options, c.estimator);
  EXPECT_FALSE(plain.head_tail_check());
  EXPECT_EQ(liex::encode_cascade(model, plain.cascade()), liex::encode_cascade(model, trained.cascade()));
  EXPECT_EQ(liex::encode_metric(model, plain.metric()), liex::encode_metric(model, trained.metric()));
  // Retrained for the plain estimator's cascade and metric, the check is the one training made.
  const auto again = lp::retrain_head_tail(model, train, plain, c.training);
  EXPECT_EQ(liex::encode_estimator(again), liex::encode_estimator(trained));
  EXPECT_THROW(lp::retrain_head_tail(model, lp::RenderedDataset<Model>{}, plain, c.training), std::invalid_argument);
}

TEST(PipelinePresets, SpeciesParametersAndOverrides) {
  const auto fish = lp::make_config(liex::render::Species::fish, lp::Preset::paper);
  EXPECT_EQ(fish.training.cascade.rounds, 7);
  EXPECT_EQ(fish.training.cascade_forest.trees, 3);
  EXPECT_EQ(fish.training.cascade_forest.tree.max_depth, 24);
  EXPECT_EQ(fish.training.cascade_forest.tree.candidate_features, 8000);
  EXPECT_FLOAT_EQ(2 * fish.training.cascade.sampling.half_x, 25.0f);
  EXPECT_EQ(fish.estimator.candidates, 40);
  const auto hand = lp::make_config(liex::render::Species::hand, lp::Preset::paper);
  EXPECT_EQ(hand.estimator.candidates, 20);
  EXPECT_EQ(hand.training.metric_forest.tree.max_depth, 20);
  EXPECT_EQ(hand.training.metric_forest.trees, 20);
  const auto mouse = lp::make_config(liex::render::Species::mouse, lp::Preset::paper);
  EXPECT_EQ(mouse.training.cascade_forest.trees, 10);
  EXPECT_EQ(mouse.training.metric_forest.tree.max_depth, 15);
  EXPECT_FLOAT_EQ(2 * mouse.training.cascade.sampling.half_x, 100.0f);
  EXPECT_DOUBLE_EQ(mouse.data.train_augment, 1.0);
  EXPECT_DOUBLE_EQ(fish.data.train_augment, 1.0);
  EXPECT_DOUBLE_EQ(lp::make_config(liex::render::Species::fish, lp::Preset::quick).data.train_augment, 0.0);
  EXPECT_DOUBLE_EQ(lp::make_config(liex::render::Species::hand, lp::Preset::standard).data.train_augment, 0.0);
  EXPECT_DOUBLE_EQ(lp::make_config(liex::render::Species::mouse, lp::Preset::quick).data.train_augment, 0.0);
  // Mouse standard / paper: 24 held-out cascade outputs per image for the metric (session 13).
  EXPECT_EQ(lp::make_config(liex::render::Species::mouse, lp::Preset::standard).training.metric_outputs_per_image, 24);
  EXPECT_EQ(lp::make_config(liex::render::Species::mouse, lp::Preset::paper).training.metric_outputs_per_image, 24);
  EXPECT_EQ(lp::make_config(liex::render::Species::mouse, lp::Preset::quick).training.metric_outputs_per_image, 4);
  EXPECT_EQ(lp::make_config(liex::render::Species::fish, lp::Preset::standard).training.metric_outputs_per_image, 8);
  // K initial poses per training image: the paper's 10, in standard too except the hand's (session 17).
  EXPECT_EQ(lp::make_config(liex::render::Species::mouse, lp::Preset::standard).training.initial_poses, 10);
  EXPECT_EQ(lp::make_config(liex::render::Species::mouse, lp::Preset::quick).training.initial_poses, 4);
  EXPECT_EQ(lp::make_config(liex::render::Species::fish, lp::Preset::standard).training.initial_poses, 10);
  EXPECT_EQ(lp::make_config(liex::render::Species::hand, lp::Preset::standard).training.initial_poses, 6);
  for (const auto species : {liex::render::Species::fish, liex::render::Species::mouse, liex::render::Species::hand})
    EXPECT_EQ(lp::make_config(species, lp::Preset::paper).training.initial_poses, 10);
  // Standard has the paper's inference structure (session 16): C 7/3/3, cascade trees 3/10/10 of
  // depth 24, R_m 20 trees of depth 15/15/20, with fewer candidate tests than the paper's 8000.
  for (const auto species : {liex::render::Species::fish, liex::render::Species::mouse, liex::render::Species::hand}) {
    const auto standard = lp::make_config(species, lp::Preset::standard);
    const auto paper = lp::make_config(species, lp::Preset::paper);
    EXPECT_EQ(standard.training.cascade.rounds, paper.training.cascade.rounds);
    EXPECT_EQ(standard.training.cascade_forest.trees, paper.training.cascade_forest.trees);
    EXPECT_EQ(standard.training.cascade_forest.tree.max_depth, 24);
    EXPECT_EQ(standard.training.cascade_forest.tree.candidate_features, 500);
    EXPECT_EQ(standard.training.metric_forest.trees, 20);
    EXPECT_EQ(standard.training.metric_forest.tree.max_depth, paper.training.metric_forest.tree.max_depth);
    EXPECT_EQ(standard.training.metric_forest.tree.candidate_features,
              species == liex::render::Species::hand ? 800 : 4000);
    EXPECT_EQ(standard.estimator.candidates, paper.estimator.candidates);
  }
  // The head/tail check (session 15): off in every preset (not a consistent gain); when switched on
  // its patch is the metric's, its tests depth differences only, its forest 10 trees of mean leaves.
  for (const auto preset : {lp::Preset::quick, lp::Preset::standard, lp::Preset::paper}) {
    const auto m = lp::make_config(liex::render::Species::mouse, preset);
    EXPECT_FALSE(m.training.head_tail_check);
    EXPECT_FLOAT_EQ(m.training.head_tail.sampling.half_x, m.training.metric.sampling.half_x);
    EXPECT_FLOAT_EQ(m.training.head_tail.sampling.surface_fraction, 0.0f);
    EXPECT_EQ(m.training.head_tail_forest.trees, 10);
    EXPECT_EQ(m.training.head_tail_forest.tree.leaf_mode, liex::learn::LeafMode::mean);
    EXPECT_FALSE(lp::make_config(liex::render::Species::fish, preset).training.head_tail_check);
    EXPECT_FALSE(lp::make_config(liex::render::Species::hand, preset).training.head_tail_check);
  }
  {
    auto h = lp::make_config(liex::render::Species::mouse, lp::Preset::quick);
    lp::apply_override(h, "headtail=1");
    lp::apply_override(h, "headtail.pairs=7");
    lp::apply_override(h, "headtail.trees=3");
    lp::apply_override(h, "headtail.use=0");
    lp::apply_override(h, "retrain.headtail=1");
    EXPECT_TRUE(h.training.head_tail_check);
    EXPECT_EQ(h.training.head_tail.pairs_per_image, 7);
    EXPECT_EQ(h.training.head_tail_forest.trees, 3);
    EXPECT_FALSE(h.estimator.head_tail_check);
    EXPECT_TRUE(h.retrain_head_tail);
    EXPECT_EQ(h.data.test_seed, 0u);
    lp::apply_override(h, "test.seed=2");
    EXPECT_EQ(h.data.test_seed, 2u);
    EXPECT_THROW(lp::apply_override(h, "test.seed=0"), std::invalid_argument);
    EXPECT_THROW(lp::apply_override(h, "test.seed=1.5"), std::invalid_argument);
  }
  // The fish (every preset) centres its initial scales on the area estimate, ŝ·U[0.95, 1.05]; the
  // mouse and the hand keep the paper's U[0.9, 1.1] around the model's scale.
  for (const auto preset : {lp::Preset::quick, lp::Preset::standard, lp::Preset::paper}) {
    const auto f = lp::make_config(liex::render::Species::fish, preset);
    EXPECT_TRUE(f.training.scale_from_area);
    for (const auto* init : {&f.training.initial, &f.estimator.initial}) {
      EXPECT_DOUBLE_EQ(init->scale_min, 0.95);
      EXPECT_DOUBLE_EQ(init->scale_max, 1.05);
    }
    // The fish (every preset): half the cascade's and the metric's tests surface-relative, and the
    // metric's perturbations small (session 14).
    EXPECT_FLOAT_EQ(f.training.cascade.sampling.surface_fraction, 0.5f);
    EXPECT_FLOAT_EQ(f.training.metric.sampling.surface_fraction, 0.5f);
    EXPECT_DOUBLE_EQ(f.training.metric.perturbation.translation_mm, 2.0);
    EXPECT_DOUBLE_EQ(f.training.metric.perturbation.uniform_rotation, 0.0);
    for (const auto species : {liex::render::Species::mouse, liex::render::Species::hand}) {
      const auto o = lp::make_config(species, preset);
      EXPECT_FALSE(o.training.scale_from_area);
      // The hand's cascade: a half (session 16); its metric: a half (session 15); the mouse's
      // cascade and metric: a quarter (session 14).
      EXPECT_FLOAT_EQ(o.training.cascade.sampling.surface_fraction, species == liex::render::Species::hand ? 0.5f : 0.25f);
      EXPECT_FLOAT_EQ(o.training.metric.sampling.surface_fraction, species == liex::render::Species::hand ? 0.5f : 0.25f);
      EXPECT_EQ(o.training.metric_outputs_per_image, preset == lp::Preset::quick ? 4 : 24);
      EXPECT_DOUBLE_EQ(o.training.metric.perturbation.translation_mm, 10.0);
      EXPECT_DOUBLE_EQ(o.training.initial.scale_min, 0.9);
    }
  }
  auto f = lp::make_config(liex::render::Species::fish, lp::Preset::quick);
  f.training.initial.area_scale = f.estimator.initial.area_scale = 8.3;
  lp::apply_override(f, "init.area=0");
  EXPECT_FALSE(f.training.scale_from_area);
  EXPECT_EQ(f.training.initial.area_scale, 0.0);
  EXPECT_EQ(f.estimator.initial.area_scale, 0.0);
  lp::apply_override(f, "init.area=1");
  EXPECT_TRUE(f.training.scale_from_area);

  auto c = lp::make_config(liex::render::Species::mouse, lp::Preset::quick);
  lp::apply_override(c, "metric.trees=17");
  lp::apply_override(c, "K_t=7");
  lp::apply_override(c, "cascade.leaf=mean");
  lp::apply_override(c, "metric.patch=30");
  lp::apply_override(c, "perturb.shift=4.5");
  lp::apply_override(c, "perturb.turn=0.5");
  lp::apply_override(c, "perturb.joint=0.2");
  lp::apply_override(c, "perturb.flip=0.1");
  EXPECT_DOUBLE_EQ(c.training.metric.perturbation.translation_mm, 4.5);
  EXPECT_DOUBLE_EQ(c.training.metric.perturbation.rotation_rad, 0.5);
  EXPECT_DOUBLE_EQ(c.training.metric.perturbation.joint_rad, 0.2);
  EXPECT_DOUBLE_EQ(c.training.metric.perturbation.uniform_rotation, 0.1);
  lp::apply_override(c, "perturb.scale=0.03");
  lp::apply_override(c, "perturb.power=2.5");
  lp::apply_override(c, "perturb.reverse=0.2");
  EXPECT_DOUBLE_EQ(c.training.metric.perturbation.reversed, 0.2);
  EXPECT_THROW(lp::apply_override(c, "perturb.reverse=1.5"), std::invalid_argument);
  EXPECT_DOUBLE_EQ(c.training.metric.perturbation.scale_log, 0.03);
  EXPECT_DOUBLE_EQ(c.training.metric.perturbation.power, 2.5);
  EXPECT_FALSE(c.retrain_metric);
  lp::apply_override(c, "retrain.metric=1");
  EXPECT_TRUE(c.retrain_metric);
  auto m = lp::make_config(liex::render::Species::mouse, lp::Preset::quick);
  EXPECT_FALSE(m.mouse_tail);
  lp::apply_override(m, "render.tail=1");
  EXPECT_TRUE(m.mouse_tail);
  auto fish_quick = lp::make_config(liex::render::Species::fish, lp::Preset::quick);
  EXPECT_THROW(lp::apply_override(fish_quick, "render.tail=1"), std::invalid_argument);
  EXPECT_DOUBLE_EQ(c.consensus_fraction, 0.25);
  lp::apply_override(c, "consensus=0.5");
  EXPECT_DOUBLE_EQ(c.consensus_fraction, 0.5);
  EXPECT_THROW(lp::apply_override(c, "consensus=1.5"), std::invalid_argument);
  lp::apply_override(c, "consensus.radius=0.5");
  EXPECT_DOUBLE_EQ(c.consensus_radius, 0.5);
  lp::apply_override(c, "consensus.radius=inf");
  EXPECT_TRUE(std::isinf(c.consensus_radius));
  EXPECT_THROW(lp::apply_override(c, "consensus.radius=0"), std::invalid_argument);
  EXPECT_THROW(lp::apply_override(c, "consensus.radius=nan"), std::invalid_argument);
  lp::apply_override(c, "init.scale_min=0.8");
  lp::apply_override(c, "init.scale_max=1.2");
  for (const auto* init : {&c.training.initial, &c.estimator.initial}) {
    EXPECT_DOUBLE_EQ(init->scale_min, 0.8);
    EXPECT_DOUBLE_EQ(init->scale_max, 1.2);
  }
  EXPECT_THROW(lp::apply_override(c, "init.scale_min=0"), std::invalid_argument);
  EXPECT_THROW(lp::apply_override(c, "init.scale_max=nan"), std::invalid_argument);
  lp::apply_override(c, "train.augment=0.5");
  EXPECT_DOUBLE_EQ(c.data.train_augment, 0.5);
  EXPECT_THROW(lp::apply_override(c, "train.augment=-1"), std::invalid_argument);
  EXPECT_EQ(c.training.metric_forest.trees, 17);
  EXPECT_EQ(c.estimator.candidates, 7);
  EXPECT_EQ(c.training.cascade_forest.tree.leaf_mode, liex::learn::LeafMode::mean);
  EXPECT_FLOAT_EQ(c.training.metric.sampling.half_x, 15.0f);
  EXPECT_THROW(lp::apply_override(c, "metric.trees"), std::invalid_argument);
  EXPECT_THROW(lp::apply_override(c, "metric.trees=many"), std::invalid_argument);
  EXPECT_THROW(lp::apply_override(c, "nonsense=1"), std::invalid_argument);
  EXPECT_THROW(lp::parse_preset("fast"), std::invalid_argument);
}

}  // namespace
