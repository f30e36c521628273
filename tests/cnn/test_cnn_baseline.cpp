// The CNN baseline (examples/baselines): the view → input/target mapping and its inverse, input
// checks, and a small network trained on a few dozen rendered mice that beats predicting the mean
// training pose on held-out frames, deterministically for a fixed seed; save/load round trip.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include <liex/pipeline/dataset.hpp>
#include <liex/pipeline/presets.hpp>
#include <liex/skeletons/mouse.hpp>

#include "baselines/cnn_baseline.hpp"
#include "baselines/cnn_method.hpp"

namespace {

namespace lp = liex::pipeline;
using Model = liex::MouseSkeleton;
using namespace liex_cnn;

lp::RenderedDataset<Model> mice(int frames, std::uint64_t seed) {
  const auto setup = liex::render::setups::mouse();
  const auto c = lp::make_config(liex::render::Species::mouse, lp::Preset::quick);
  lp::DatasetOptions o;
  o.seed = seed;
  o.threads = 0;
  return lp::render_dataset(Model{}, setup, lp::poses_from_sampler(setup, frames, seed), c.view, o);
}

const lp::RenderedDataset<Model>& train_set() {
  static const auto set = mice(64, 21);
  return set;
}
const lp::RenderedDataset<Model>& test_set() {
  static const auto set = mice(24, 22);
  return set;
}

CnnOptions small_net(int epochs) {
  CnnOptions o;
  o.input = 48;
  o.width = 8;
  o.fc = 128;
  o.dropout = 0.2;
  o.epochs = epochs;
  o.batch = 16;
  o.learning_rate = 2e-3;
  o.threads = 1;  // one thread: fast enough, and robust when ctest runs tests side by side
  o.seed = 7;
  return o;
}

double mean_joint_error(const std::vector<float>& t, const CnnFrame& f, const std::vector<Eigen::Vector3d>& truth) {
  std::vector<Eigen::Vector3d> p(truth.size());
  target_to_joints(t, f, p);
  double e = 0;
  for (std::size_t j = 0; j < truth.size(); ++j) e += (p[j] - truth[j]).norm();
  return e / static_cast<double>(truth.size());
}

TEST(CnnInput, CropIsSquareRescaledAndTheTargetMappingInvertsExactly) {
  const Model model;
  const auto& set = train_set();
  ASSERT_GE(set.size(), 60);
  for (int i = 0; i < 5; ++i) {
    const auto& ex = set.examples[static_cast<std::size_t>(i)];
    const CnnFrame f = make_cnn_frame(ex.view, {64, 0.0});
    ASSERT_EQ(f.image.size(), 64u * 64u);
    EXPECT_GT(f.pixels, 100);
    float lo = 1e9f, hi = -1e9f;
    int object = 0;
    for (float v : f.image) {
      lo = std::min(lo, v), hi = std::max(hi, v);
      object += v > 0;
    }
    EXPECT_GE(lo, 0.0f);
    EXPECT_LE(hi, 255.0f + 1e-3f);
    EXPECT_GT(hi, 200.0f);                  // the nearest object pixels are bright
    EXPECT_GT(object, 64 * 64 / 10);        // the object fills a good part of the crop
    EXPECT_LT(object, 64 * 64);             // and the square crop shows some background
    // The reference (object centroid) lies near the spine; the scale is the crop's width in mm.
    EXPECT_LT((f.reference - ex.truth[2].translation().cast<double>()).norm(), 60.0);
    EXPECT_GT(f.scale_mm, 30.0);
    EXPECT_LT(f.scale_mm, 250.0);
    const auto truth = true_joints(model, ex);
    const auto t = joints_to_target(truth, f);
    ASSERT_EQ(t.size(), 3u * static_cast<std::size_t>(model.num_joints()));
    for (float v : t) EXPECT_LT(std::abs(v), 2.0f);  // targets within a couple of crop widths
    auto back = liex::make_joint_array<Model::Vector3>(model, Model::Vector3::Zero());
    target_to_joints(t, f, back);
    for (int j = 0; j < model.num_joints(); ++j)
      EXPECT_LT((back[static_cast<std::size_t>(j)].cast<double>() - truth[static_cast<std::size_t>(j)]).norm(), 1e-3);
    // A fixed scale changes the unit only.
    const CnnFrame g = make_cnn_frame(ex.view, {64, 50.0});
    EXPECT_EQ(g.image, f.image);
    EXPECT_DOUBLE_EQ(g.scale_mm, 50.0);
    EXPECT_NEAR(mean_joint_error(joints_to_target(truth, g), g, truth), 0.0, 1e-4);
  }
}

TEST(CnnInput, RejectsEmptyViewsAndBadSizes) {
  liex::DepthImage empty(10, 10);
  liex::DepthView view{&empty, {}};
  EXPECT_THROW(make_cnn_frame(view, {32, 0.0}), std::invalid_argument);
  EXPECT_THROW(make_cnn_frame(liex::DepthView{}, {32, 0.0}), std::invalid_argument);
  empty(3, 4) = 800.0f;
  EXPECT_NO_THROW(make_cnn_frame(view, {32, 0.0}));
  EXPECT_THROW(make_cnn_frame(view, {0, 0.0}), std::invalid_argument);
  EXPECT_THROW(make_cnn_frame(view, {32, -1.0}), std::invalid_argument);
  std::vector<Eigen::Vector3d> two(2);
  EXPECT_THROW(target_to_joints(std::vector<float>(5), CnnFrame{}, two), std::invalid_argument);

  CnnRegressor r;
  EXPECT_FALSE(r.trained());
  EXPECT_THROW(r.predict(std::vector<float>(48 * 48)), std::logic_error);
  std::vector<CnnSample> bad(3, CnnSample{std::vector<float>(48 * 48, 0.0f), {1.0f, 2.0f}});
  bad[2].target.pop_back();
  EXPECT_THROW(r.train(bad, small_net(1)), std::invalid_argument);
  bad[2].target.push_back(0.0f);
  bad[1].image.resize(10);
  EXPECT_THROW(r.train(bad, small_net(1)), std::invalid_argument);
  EXPECT_THROW(CnnRegressor::load("/nonexistent/cnn.pt"), std::runtime_error);
}

TEST(CnnRegressor, BeatsTheMeanTrainingPoseAndIsDeterministic) {
  const Model model;
  const auto& train = train_set();
  const auto& test = test_set();
  const CnnInputOptions io{48, 0.0};
  std::vector<CnnSample> samples;
  for (const auto& ex : train.examples) samples.push_back(make_cnn_sample(model, ex, io));
  // The mean training pose, placed at each test frame's reference in its units: the baseline.
  std::vector<float> mean(samples.front().target.size(), 0.0f);
  for (const auto& s : samples)
    for (std::size_t k = 0; k < mean.size(); ++k) mean[k] += s.target[k] / static_cast<float>(samples.size());

  CnnRegressor cnn;
  const CnnOptions o = small_net(25);
  const CnnTrainingReport rep = cnn.train(samples, o);
  ASSERT_EQ(rep.epochs, 25);
  ASSERT_EQ(rep.train_loss.size(), 25u);
  EXPECT_TRUE(rep.validation_loss.empty());
  EXPECT_GT(rep.parameters, 10000);
  EXPECT_EQ(cnn.parameters(), rep.parameters);
  EXPECT_EQ(cnn.outputs(), 3 * model.num_joints());
  EXPECT_LT(rep.train_loss.back(), 0.5 * rep.train_loss.front());
  EXPECT_LT(cnn.loss(samples), rep.train_loss.front());  // evaluation-mode loss on the training set

  double e_cnn = 0, e_mean = 0;
  std::vector<std::vector<float>> predictions;
  for (const auto& ex : test.examples) {
    const CnnFrame f = make_cnn_frame(ex.view, io);
    const auto truth = true_joints(model, ex);
    predictions.push_back(cnn.predict(f.image));
    e_cnn += mean_joint_error(predictions.back(), f, truth);
    e_mean += mean_joint_error(mean, f, truth);
  }
  e_cnn /= test.size(), e_mean /= test.size();
  std::printf("held-out mean joint error: CNN %.2f mm, mean training pose %.2f mm (final training loss %.4f)\n", e_cnn, e_mean,
              rep.train_loss.back());
  EXPECT_LT(e_cnn, 0.85 * e_mean) << "CNN " << e_cnn << " mm vs mean pose " << e_mean << " mm";

  // Same seed, same data → the same network.
  CnnRegressor again;
  again.train(samples, o);
  for (std::size_t i = 0; i < 4; ++i) {
    const CnnFrame f = make_cnn_frame(test.examples[i].view, io);
    EXPECT_EQ(again.predict(f.image), predictions[i]) << "frame " << i;
  }

  // Save and load reproduce the predictions.
  const auto path = std::filesystem::temp_directory_path() / "liex_test_cnn_model.pt";
  cnn.save(path);
  const CnnRegressor loaded = CnnRegressor::load(path);
  std::filesystem::remove(path);
  EXPECT_EQ(loaded.input(), 48);
  for (std::size_t i = 0; i < 4; ++i) {
    const CnnFrame f = make_cnn_frame(test.examples[i].view, io);
    EXPECT_EQ(loaded.predict(f.image), predictions[i]) << "frame " << i;
  }
}

TEST(CnnMethod, RunsAsAPipelineMethodWithPresetOverrides) {
  const Model model;
  auto c = lp::make_config(liex::render::Species::mouse, lp::Preset::quick);
  EXPECT_EQ(c.cnn.input, 64);
  EXPECT_EQ(c.cnn.epochs, 30);
  EXPECT_EQ(c.cnn.threads, 1);
  lp::apply_override(c, "cnn.threads=2");
  EXPECT_EQ(c.cnn.threads, 2);
  lp::apply_override(c, "cnn.threads=1");
  const auto standard = lp::make_config(liex::render::Species::fish, lp::Preset::standard);
  EXPECT_EQ(standard.cnn.epochs, 50);  // the paper's 50 epochs
  const auto paper = lp::make_config(liex::render::Species::hand, lp::Preset::paper);
  EXPECT_EQ(paper.cnn.input, 224);     // AlexNet's input and widths
  EXPECT_EQ(paper.cnn.width, 64);
  EXPECT_EQ(paper.cnn.fc, 4096);
  lp::apply_override(c, "cnn.epochs=3");
  lp::apply_override(c, "cnn.input=40");
  lp::apply_override(c, "cnn.width=4");
  lp::apply_override(c, "cnn.fc=32");
  lp::apply_override(c, "cnn.batch=16");
  lp::apply_override(c, "cnn.lr=0.002");
  EXPECT_EQ(c.cnn.epochs, 3);
  EXPECT_DOUBLE_EQ(c.cnn.learning_rate, 0.002);
  EXPECT_THROW(lp::apply_override(c, "cnn.epochs=many"), std::invalid_argument);
  const auto out = run_cnn_method(model, train_set(), test_set(), c.cnn, 3, true, "mouse", {});
  EXPECT_EQ(out.result.name, "cnn");
  EXPECT_EQ(out.result.errors.frames, test_set().size());
  EXPECT_TRUE(std::isfinite(out.result.errors.mean_joint_error_mm));
  EXPECT_GT(out.result.fps, 0.0);
  EXPECT_EQ(out.report.epochs, 3);
  EXPECT_EQ(out.report.validation_loss.size(), 3u);
  const auto plot = cnn_loss_plot("loss", out.report);
  ASSERT_EQ(plot.series.size(), 2u);
  EXPECT_EQ(plot.series[0].x.size(), 3u);
}

}  // namespace
