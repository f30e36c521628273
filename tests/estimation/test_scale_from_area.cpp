// The per-frame scale estimate from the object's area (scale_from_area.hpp) and the initial poses
// centred on it.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

#include <liex/estimation/initial_poses.hpp>
#include <liex/estimation/scale_from_area.hpp>
#include <liex/skeletons/fish.hpp>

#include "rendered_set.hpp"

namespace {

liex::DepthView plane_view(liex::DepthImage& image, int w, int h, float z, int object_pixels) {
  image.resize(w, h);
  for (int i = 0; i < object_pixels; ++i) image.data()[i] = z;
  liex::DepthView view;
  view.depth = &image;
  view.camera.fx = 500.0f;
  view.camera.fy = -400.0f;  // a flipped v axis: the area uses |fy|
  view.camera.cx = static_cast<float>(w) / 2;
  view.camera.cy = static_cast<float>(h) / 2;
  view.camera.width = w;
  view.camera.height = h;
  return view;
}

TEST(ScaleFromArea, AreaOfAPlaneFacingTheCamera) {
  liex::DepthImage image;
  const auto view = plane_view(image, 20, 10, 800.0f, 37);
  // 37 pixels at 800 mm, each 800/500 × 800/400 mm.
  EXPECT_NEAR(liex::object_area_mm2(view), 37 * (800.0 / 500.0) * (800.0 / 400.0), 1e-9);
  // Invalid pixels (0, NaN, +∞) do not count.
  image.data()[100] = std::numeric_limits<float>::quiet_NaN();
  image.data()[101] = std::numeric_limits<float>::infinity();
  EXPECT_NEAR(liex::object_area_mm2(view), 37 * 3.2, 1e-9);
  // Twice as far, four times the area per pixel: the same object at 2× the scale covers the same
  // pixels at 2× the distance.
  liex::DepthImage far_image;
  EXPECT_NEAR(std::sqrt(liex::object_area_mm2(plane_view(far_image, 20, 10, 1600.0f, 37))) /
                  std::sqrt(liex::object_area_mm2(view)), 2.0, 1e-12);
}

TEST(ScaleFromArea, CalibrationIsTheMedianRatioAndSkipsBadViews) {
  std::vector<liex::DepthImage> images(4);
  std::vector<liex::DepthView> views;
  for (int i = 0; i < 4; ++i) views.push_back(plane_view(images[static_cast<std::size_t>(i)], 10, 10, 500.0f, 25 * (i + 1)));
  // A pixel covers 1 × 1.25 mm² at 500 mm, so √A = 5·√(i + 1)·u mm with u = √1.25.
  const double unit = std::sqrt(1.0 * 1.25);
  std::vector<double> scales{1.0, std::sqrt(2.0), std::sqrt(3.0) * 2.0, std::numeric_limits<double>::quiet_NaN()};
  // Ratios 5u, 5u, 2.5u and a NaN one (left out): the median of three is 5u.
  EXPECT_NEAR(liex::calibrate_area_scale(views, scales), 5 * unit, 1e-9);
  scales.pop_back();
  EXPECT_THROW((void)liex::calibrate_area_scale(views, scales), std::invalid_argument);  // 4 views, 3 scales
  views.pop_back();
  scales[1] = 2.0;  // ratios 5u, 2.5√2u, 2.5u: the median is 2.5√2u
  EXPECT_NEAR(liex::calibrate_area_scale(views, scales), 2.5 * std::sqrt(2.0) * unit, 1e-9);
  const std::vector<double> zeros(3, 0.0);
  try {
    (void)liex::calibrate_area_scale(views, zeros, "fish training");
    FAIL() << "no usable view must throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("fish training: no view"), std::string::npos) << e.what();
  }
}

TEST(ScaleFromArea, EstimateFallsBackToTheModelScale) {
  liex::DepthImage image;
  const auto view = plane_view(image, 10, 10, 500.0f, 16);
  const double root_area = std::sqrt(liex::object_area_mm2(view));
  EXPECT_NEAR(liex::area_scale_estimate(view, 4.0, 1.0), root_area / 4.0, 1e-12);
  EXPECT_EQ(liex::area_scale_estimate(view, 0.0, 0.7), 0.7);  // no calibration: the model's scale
  liex::DepthImage empty;
  EXPECT_EQ(liex::area_scale_estimate(plane_view(empty, 10, 10, 500.0f, 0), 4.0, 0.7), 0.7);  // no pixels
  auto nan_camera = view;
  nan_camera.camera.fx = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(liex::area_scale_estimate(nan_camera, 4.0, 0.7), 0.7);
}

// An object cut off by the frame's border (or the region of interest) shows only part of its area:
// make_object_view marks its view clipped, which keeps the model's scale and stays out of the
// calibration.
TEST(ScaleFromArea, ClippedViewsKeepTheModelScale) {
  liex::PinholeCamera<double> camera;
  camera.fx = camera.fy = 500;
  camera.cx = 20, camera.cy = 15;
  camera.width = 40, camera.height = 30;
  const auto blob = [&](int u0, int v0) {
    liex::DepthImage d(40, 30);
    for (int v = v0; v < v0 + 6; ++v)
      for (int u = u0; u < u0 + 8; ++u) d(u, v) = 600.0f;
    return d;
  };
  liex::ObjectViewOptions o;
  liex::ObjectViewWorkspace ws;
  Eigen::Vector3d start;
  EXPECT_FALSE(liex::make_object_view(blob(10, 10), camera, o, ws, start).clipped);
  for (const auto& [u0, v0] : std::vector<std::pair<int, int>>{{0, 10}, {32, 10}, {10, 0}, {10, 24}})
    EXPECT_TRUE(liex::make_object_view(blob(u0, v0), camera, o, ws, start).clipped) << u0 << ", " << v0;
  o.foreground.roi = liex::PixelBox{10, 5, 30, 25};  // the blob at (10, 10) starts on the ROI's edge
  EXPECT_TRUE(liex::make_object_view(blob(10, 10), camera, o, ws, start).clipped);
  o.foreground.roi = liex::PixelBox{5, 5, 30, 25};
  EXPECT_FALSE(liex::make_object_view(blob(10, 10), camera, o, ws, start).clipped);

  liex::DepthImage image;
  auto view = plane_view(image, 10, 10, 500.0f, 16);
  view.clipped = true;
  EXPECT_EQ(liex::area_scale_estimate(view, 4.0, 0.7), 0.7);
  liex::DepthImage other;
  const auto whole = plane_view(other, 10, 10, 500.0f, 64);
  const std::vector<liex::DepthView> views{view, whole};
  const std::vector<double> scales{1.0, 1.0};
  EXPECT_NEAR(liex::calibrate_area_scale(views, scales), std::sqrt(liex::object_area_mm2(whole)), 1e-9);
}

TEST(ScaleFromArea, InitialPosesAreCentredOnTheEstimate) {
  const liex::FishSkeleton model;
  liex::DepthImage image;
  const auto view = plane_view(image, 10, 10, 430.0f, 30);
  liex::InitialPoseOptions o;
  o.area_scale = std::sqrt(liex::object_area_mm2(view)) / 0.8;  // this view: ŝ = 0.8
  liex::Rng rng(5);
  std::vector<liex::PoseCandidate<liex::FishSkeleton>> poses;
  liex::initial_poses(model, view, Eigen::Vector3d(0, 0, 430), 50, rng, poses, o);
  double lo = 1e9, hi = 0;
  for (const auto& c : poses) lo = std::min(lo, c.scale), hi = std::max(hi, c.scale);
  EXPECT_GE(lo, 0.8 * 0.9 - 1e-12);
  EXPECT_LE(hi, 0.8 * 1.1 + 1e-12);
  EXPECT_LT(lo, 0.8 * 0.95);  // the whole relative range is used
  EXPECT_GT(hi, 0.8 * 1.05);
  // Without a calibration the view form is the paper's: around the model's scale, the same draws.
  o.area_scale = 0;
  liex::Rng rng_a(5), rng_b(5);
  std::vector<liex::PoseCandidate<liex::FishSkeleton>> a, b;
  liex::initial_poses(model, view, Eigen::Vector3d(0, 0, 430), 8, rng_a, a, o);
  liex::initial_poses(model, Eigen::Vector3d(0, 0, 430), 8, rng_b, b, o);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].scale, b[i].scale);
}

// On rendered fish of the pose sampler (scales 0.8–1.1, free bends, pitch, roll, sensor noise), a
// calibration on 40 frames estimates the scale of 30 other frames to a few per cent.
TEST(ScaleFromArea, RenderedFishScalesAreEstimated) {
  const liex::FishSkeleton model;
  liex::ObjectViewOptions vo;
  vo.foreground.far = static_cast<float>(liex::render::setups::fish_tank_bottom_mm - 0.3);
  const auto train = liex_test::render_set(model, liex::render::Species::fish, 40, 21, vo);
  const auto test = liex_test::render_set(model, liex::render::Species::fish, 30, 22, vo);
  std::vector<liex::DepthView> views;
  std::vector<double> scales;
  for (const auto& ex : train.examples) views.push_back(ex.view), scales.push_back(ex.truth_scale);
  const double k = liex::calibrate_area_scale(views, scales);
  double sum = 0, worst = 0, lo = 1e9, hi = 0;
  for (const auto& ex : test.examples) {
    const double rel = liex::area_scale_estimate(ex.view, k, 1.0) / ex.truth_scale - 1.0;
    sum += std::abs(rel);
    worst = std::max(worst, std::abs(rel));
    lo = std::min(lo, static_cast<double>(ex.truth_scale)), hi = std::max(hi, static_cast<double>(ex.truth_scale));
  }
  EXPECT_GT(hi - lo, 0.15);  // the test frames do differ in size
  EXPECT_LT(sum / static_cast<double>(test.examples.size()), 0.03) << "mean |relative error|";
  EXPECT_LT(worst, 0.08);
}

}  // namespace
