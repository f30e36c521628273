// The pose-indexed depth feature: the SSE2 form of evaluate_pose_feature against the plain form,
// bit for bit, over random poses, offsets, cameras and images with every kind of pixel.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include <liex/estimation/pose_features.hpp>

namespace {

// A small image whose pixels are valid depths, 0, negative, NaN or ±∞.
liex::DepthImage random_image(liex::Rng& rng, int w, int h) {
  liex::DepthImage im(w, h);
  const float inf = std::numeric_limits<float>::infinity();
  for (float& d : im.pixels()) {
    const double k = liex::uniform01(rng);
    d = k < 0.6   ? liex::uniform<float>(rng, 100.0f, 1500.0f)
        : k < 0.7 ? 0.0f
        : k < 0.8 ? -5.0f
        : k < 0.9 ? std::numeric_limits<float>::quiet_NaN()
        : k < 0.95 ? inf
                   : -inf;
  }
  return im;
}

// Positions in front of, near and behind the camera; some NaN; rotations not necessarily
// orthonormal (the evaluation must not care).
liex::FeatureAnchor random_anchor(liex::Rng& rng) {
  liex::FeatureAnchor a;
  for (int i = 0; i < 9; ++i) a.rotation.data()[i] = liex::uniform<float>(rng, -1.2f, 1.2f);
  a.position = Eigen::Vector3f(liex::uniform<float>(rng, -40.0f, 40.0f), liex::uniform<float>(rng, -40.0f, 40.0f),
                               liex::uniform<float>(rng, -20.0f, 900.0f));
  const double k = liex::uniform01(rng);
  if (k < 0.05) a.position.z() = 1e-3f;
  else if (k < 0.1) a.position.z() = 0.0f;
  else if (k < 0.13) a.position.x() = std::numeric_limits<float>::quiet_NaN();
  else if (k < 0.16) a.rotation(2, 1) = std::numeric_limits<float>::quiet_NaN();
  a.scale = liex::uniform<float>(rng, 0.5f, 1.5f);
  return a;
}

bool same_value(float a, float b) {
  return (std::isnan(a) && std::isnan(b)) || std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b);
}

TEST(PoseFeature, SimdEvaluationEqualsThePlainFormBitForBit) {
  liex::Rng rng(2027);
  liex::OffsetSampling sampling;
  sampling.half_z = 30.0f;
  sampling.surface_fraction = 0.3f;
  long compared = 0, on_object = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int w = 1 + static_cast<int>(liex::uniform_index(rng, 90)), h = 1 + static_cast<int>(liex::uniform_index(rng, 70));
    const liex::DepthImage image = random_image(rng, w, h);
    liex::DepthView view;
    view.depth = &image;
    view.camera.fx = liex::uniform<float>(rng, 50.0f, 300.0f);
    view.camera.fy = liex::uniform<float>(rng, 50.0f, 300.0f);
    view.camera.cx = liex::uniform<float>(rng, -5.0f, static_cast<float>(w) + 5.0f);
    view.camera.cy = liex::uniform<float>(rng, -5.0f, static_cast<float>(h) + 5.0f);
    for (int k = 0; k < 200; ++k) {
      const liex::FeatureAnchor a = random_anchor(rng);
      liex::PoseIndexedFeature f = liex::sample_pose_feature(sampling, rng);
      if (k % 17 == 0) f.u[1] = 1e7f;  // far off the image
      const float simd = liex::evaluate_pose_feature(view, a, f), plain = liex::evaluate_pose_feature_scalar(view, a, f);
      ASSERT_TRUE(same_value(simd, plain)) << "trial " << trial << " feature " << k << ": " << simd << " vs " << plain;
      ++compared;
      const Eigen::Vector3f pu = a.position + a.scale * (a.rotation * Eigen::Vector3f(f.u[0], f.u[1], f.u[2]));
      if (liex::depth_at(image, view.camera, pu) != liex::kBackgroundDepth) ++on_object;
    }
  }
  EXPECT_EQ(compared, 40000);
  EXPECT_GT(on_object, 4000);  // a tenth of the first reads land on valid pixels, not on the background
}

TEST(PoseFeature, EmptyImageReadsTheBackgroundEverywhere) {
  const liex::DepthImage empty;
  liex::DepthView view;
  view.depth = &empty;
  liex::FeatureAnchor a;
  a.position = Eigen::Vector3f(0, 0, 500);
  liex::PoseIndexedFeature f;
  f.u[0] = 10;
  EXPECT_EQ(liex::evaluate_pose_feature(view, a, f), 0.0f);
  f.kind = liex::PoseFeatureKind::surface;
  EXPECT_EQ(liex::evaluate_pose_feature(view, a, f), liex::kBackgroundDepth - 500.0f);
}

}  // namespace
