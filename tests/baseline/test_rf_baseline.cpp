// The paper's RF baseline (F1 location + heading, F2 joint votes, skeleton fit) on small rendered sets.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <unistd.h>

#include <liex/baseline/rf_baseline.hpp>
#include <liex/skeletons/fish.hpp>  // the wrong-skeleton load checks
#include <liex/skeletons/mouse.hpp>

#include "estimation/rendered_set.hpp"

namespace {

using Mouse = liex::MouseSkeleton;
using MouseBaseline = liex::baseline::RFBaseline<Mouse>;

/// Tiny forests: seconds to train under ASan.
liex::baseline::RFBaselineParams small_params() {
  liex::baseline::RFBaselineParams p;
  p.f1.trees = 3;
  p.f2.trees = 4;
  for (auto* f : {&p.f1, &p.f2}) {
    f->tree.max_depth = 14;
    f->tree.candidate_features = 60;
    f->tree.candidate_thresholds = 8;
  }
  p.train_pixels = 60;
  p.test_pixels = 80;
  p.threads = 2;
  p.quiet = true;
  return p;
}

template <class M>
double mean_error(const M& model, const liex::JointArray<M, typename M::Vector3>& p, const liex::TrainingExample<M>& ex) {
  double s = 0;
  for (int j = 0; j < model.num_joints(); ++j) s += (p[static_cast<std::size_t>(j)] - ex.truth[static_cast<std::size_t>(j)].translation()).norm();
  return s / model.num_joints();
}

/// Wrapped |a − b| on the circle.
double angle_error(double a, double b) {
  return std::abs(std::remainder(a - b, 2.0 * std::numbers::pi));
}

/// The naive baseline: the mean training pose centred on the object's start point (the centre of its
/// point cloud at its mean depth) with the orientation unknown — its error averaged over 8 evenly
/// spaced headings.
template <class M>
double naive_error(const M& model, const liex::baseline::RFBaseline<M>& rf, const liex::TrainingExample<M>& ex,
                   const Eigen::Vector3d& start) {
  double sum = 0;
  const auto& mp = rf.mean_pose();
  for (int k = 0; k < 8; ++k) {
    const double b = k * std::numbers::pi / 4, c = std::cos(b), s = std::sin(b);
    auto p = liex::make_joint_array<typename M::Vector3>(model, M::Vector3::Zero());
    for (int j = 0; j < model.num_joints(); ++j) {
      const double x = mp[static_cast<std::size_t>(3 * j)], y = mp[static_cast<std::size_t>(3 * j + 1)],
                   z = mp[static_cast<std::size_t>(3 * j + 2)];
      p[static_cast<std::size_t>(j)] = start + Eigen::Vector3d(c * x - s * y, s * x + c * y, z);
    }
    sum += mean_error(model, p, ex);
  }
  return sum / 8;
}

class RFBaselineMouse : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    train_ = new liex_test::RenderedSet<Mouse>(liex_test::render_set(model(), liex::render::Species::mouse, 200, 11, liex_test::mouse_view()));
    test_ = new liex_test::RenderedSet<Mouse>(liex_test::render_set(model(), liex::render::Species::mouse, 30, 12, liex_test::mouse_view()));
    rf_ = new MouseBaseline(MouseBaseline::train(model(), train_->examples, small_params()));
  }
  static void TearDownTestSuite() {
    delete rf_;
    delete test_;
    delete train_;
  }
  static const Mouse& model() {
    static const Mouse m;
    return m;
  }
  static liex_test::RenderedSet<Mouse>* train_;
  static liex_test::RenderedSet<Mouse>* test_;
  static MouseBaseline* rf_;
};
liex_test::RenderedSet<Mouse>* RFBaselineMouse::train_ = nullptr;
liex_test::RenderedSet<Mouse>* RFBaselineMouse::test_ = nullptr;
MouseBaseline* RFBaselineMouse::rf_ = nullptr;

TEST_F(RFBaselineMouse, BeatsTheNaiveBaselineByFar) {
  const Mouse& m = model();
  MouseBaseline::Workspace ws;
  double err = 0, voted_err = 0, naive = 0, centre_err = 0, heading_err = 0;
  int flips = 0;
  std::size_t visited = 0;
  const int n = static_cast<int>(test_->examples.size());
  for (int e = 0; e < n; ++e) {
    const auto& ex = test_->examples[static_cast<std::size_t>(e)];
    const auto r = rf_->estimate(ex.view, ws);
    err += mean_error(m, r.positions, ex);
    voted_err += mean_error(m, r.voted, ex);
    naive += naive_error(m, *rf_, ex, test_->starts[static_cast<std::size_t>(e)]);
    centre_err += (r.centre.cast<float>() - MouseBaseline::joint_centroid(m, ex.truth)).norm();
    const double he = angle_error(r.heading_rad, MouseBaseline::heading(ex.truth));
    heading_err += he;
    flips += he > std::numbers::pi / 2;
    visited += r.nodes_visited;
    EXPECT_EQ(r.pixels, 80);
    EXPECT_GT(r.nodes_visited, 0u);
  }
  err /= n;
  voted_err /= n;
  naive /= n;
  std::printf("mouse RF baseline (200 train / 30 test, tiny forests): fitted %.2f mm, voted %.2f mm, naive %.2f mm; "
              "F1 centre %.2f mm, heading %.1f deg (%d flips); %.0f nodes/frame\n",
              err, voted_err, naive, centre_err / n, heading_err / n * 180 / std::numbers::pi, flips,
              static_cast<double>(visited) / n);
  EXPECT_LT(err, 0.65 * naive);
  EXPECT_LT(centre_err / n, 8.0);
}

TEST_F(RFBaselineMouse, SaveLoadRoundTripGivesIdenticalEstimates) {
  const auto dir = std::filesystem::temp_directory_path() / ("liex-test-rf-baseline-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / "mouse.liex";
  rf_->save(path);
  const auto loaded = MouseBaseline::load(path, model());
  liex::ByteWriter a, b;
  rf_->write(a);
  loaded.write(b);
  EXPECT_EQ(a.bytes(), b.bytes());
  MouseBaseline::Workspace ws1, ws2;
  for (std::size_t e = 0; e < 10; ++e) {
    const auto r1 = rf_->estimate(test_->examples[e].view, ws1);
    const auto r2 = loaded.estimate(test_->examples[e].view, ws2);
    for (int j = 0; j < model().num_joints(); ++j) EXPECT_EQ(r1.positions[static_cast<std::size_t>(j)], r2.positions[static_cast<std::size_t>(j)]);
    EXPECT_EQ(r1.heading_rad, r2.heading_rad);
    EXPECT_EQ(r1.nodes_visited, r2.nodes_visited);
  }
  // A reused workspace gives the same answer as a fresh one (no state carried between frames).
  MouseBaseline::Workspace fresh;
  const auto again = rf_->estimate(test_->examples[9].view, ws1);
  const auto once = rf_->estimate(test_->examples[9].view, fresh);
  EXPECT_EQ(again.positions[0], once.positions[0]);

  // Wrong skeleton (in the container, and in the payload's joint count), truncation: errors that say which.
  const liex::FishSkeleton fish;
  try {
    (void)liex::baseline::RFBaseline<liex::FishSkeleton>::load(path, fish);
    ADD_FAILURE() << "loading a mouse model for the fish skeleton did not throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("skeleton"), std::string::npos) << e.what();
  }
  try {
    liex::ByteReader r(a.bytes(), "payload");
    (void)liex::baseline::RFBaseline<liex::FishSkeleton>::read(r, fish);
    ADD_FAILURE() << "reading a mouse payload for the fish skeleton did not throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("5 joints"), std::string::npos) << e.what();
  }
  {
    std::ifstream in(path, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream out(dir / "truncated.liex", std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  }
  EXPECT_THROW((void)MouseBaseline::load(dir / "truncated.liex", model()), std::runtime_error);
  std::filesystem::remove_all(dir);
}

TEST_F(RFBaselineMouse, TrainingIsIdenticalForOneAndTwoThreads) {
  const std::span<const liex::TrainingExample<Mouse>> few(train_->examples.data(), 60);
  auto p = small_params();
  p.f1.trees = p.f2.trees = 2;
  p.threads = 1;
  const auto one = MouseBaseline::train(model(), few, p);
  p.threads = 2;
  const auto two = MouseBaseline::train(model(), few, p);
  liex::ByteWriter a, b;
  one.write(a);
  two.write(b);
  EXPECT_GT(a.bytes().size(), 1000u);
  EXPECT_EQ(a.bytes(), b.bytes());
  p.seed = 2;
  const auto other = MouseBaseline::train(model(), few, p);
  liex::ByteWriter c;
  other.write(c);
  EXPECT_NE(a.bytes(), c.bytes());
}

TEST(RFBaseline, RejectsBadInput) {
  const Mouse m;
  EXPECT_THROW((void)MouseBaseline::train(m, {}, small_params()), std::invalid_argument);
  const auto set = liex_test::render_set(m, liex::render::Species::mouse, 3, 5, liex_test::mouse_view());
  const auto rf = MouseBaseline::train(m, set.examples, small_params());
  liex::DepthImage empty(8, 8);
  liex::DepthView view{&empty, set.examples[0].view.camera};
  MouseBaseline::Workspace ws;
  EXPECT_THROW((void)rf.estimate(view, ws), std::invalid_argument);
}

TEST(ShottonFeatures, DepthInvariantOffsetsAndTurns) {
  using namespace liex::baseline;
  // A 40 × 40 image: a flat object at depth d over columns 10..29, rows 10..29.
  auto make = [](float d) {
    liex::DepthImage img(40, 40);
    for (int r = 10; r < 30; ++r)
      for (int c = 10; c < 30; ++c) img(c, r) = d;
    return img;
  };
  const liex::DepthImage near = make(500.0f), far = make(1000.0f);
  liex::DepthView vn{&near, {}}, vf{&far, {}};
  vn.camera.fx = vn.camera.fy = vf.camera.fx = vf.camera.fy = 500.0f;
  ShottonFeature f;
  f.u[0] = 8.0f * 500.0f;  // 8 px right at 500 mm, 4 px at 1000 mm
  // From pixel (25, 20): 8 px right leaves the object at 500 mm, 4 px right stays on it at 1000 mm.
  EXPECT_FLOAT_EQ(evaluate_shotton(near, make_shotton_pixel(vn, 25, 20, 500.0f), f), liex::kBackgroundDepth - 500.0f);
  EXPECT_FLOAT_EQ(evaluate_shotton(far, make_shotton_pixel(vf, 25, 20, 1000.0f), f), 0.0f);
  // Turned by +90°: the offset points down the image (+v) for fx = fy, up for fy < 0.
  ShottonPixel p = make_shotton_pixel(vf, 20, 27, 1000.0f, 0.0f, 1.0f);
  EXPECT_FLOAT_EQ(evaluate_shotton(far, p, f), liex::kBackgroundDepth - 1000.0f);  // (20.5, 31.5): off
  liex::DepthView flipped = vf;
  flipped.camera.fy = -500.0f;
  p = make_shotton_pixel(flipped, 20, 27, 1000.0f, 0.0f, 1.0f);
  EXPECT_FLOAT_EQ(evaluate_shotton(far, p, f), 0.0f);  // (20.5, 23.5): on the object
}

}  // namespace
