// Ray casting through the renderer: analytic depths of known primitives and of the background, and
// the bounding-box path against full-image ray casting.
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "liex/render/depth_renderer.hpp"
#include "liex/render/pose_sampler.hpp"
#include "liex/render/setups.hpp"
#include "render_helpers.hpp"

namespace {

using namespace liex::render;
using V3 = Eigen::Vector3f;

TEST(RenderRaycast, SphereOverFloorHasAnalyticDepth) {
  const RenderSetup setup = setups::mouse();
  DepthRenderer r = liex_render_test::ideal_renderer(setup);
  const auto& cam = setup.camera;
  const Eigen::Vector3d c(30.0, -20.0, 850.0);
  const double rad = 12.0;
  Scene scene;
  scene.add(Primitive::sphere(c.cast<float>(), float(rad)));
  liex::DepthImage img;
  r.render(scene, 1, img);
  // The pixel nearest to the centre's projection sees ≈ z − r; every pixel matches the analytic
  // ray–sphere depth, or the floor (880 mm) where the ray misses the sphere.
  const Eigen::Vector2d uv = cam.project(c);
  const int uc = int(std::lround(uv.x())), vc = int(std::lround(uv.y()));
  EXPECT_NEAR(img(uc, vc), c.z() - rad, 0.05);
  int on_sphere = 0;
  for (int v = vc - 40; v <= vc + 40; ++v)
    for (int u = uc - 40; u <= uc + 40; ++u) {
      const Eigen::Vector3d d((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
      const double b = d.dot(c), disc = b * b - d.squaredNorm() * (c.squaredNorm() - rad * rad);
      if (disc >= 0) {
        ++on_sphere;
        ASSERT_NEAR(img(u, v), (b - std::sqrt(disc)) / d.squaredNorm(), 2e-3) << u << "," << v;
      } else {
        ASSERT_NEAR(img(u, v), setups::mouse_floor_mm, 1e-3) << u << "," << v;
      }
    }
  // Projected area ≈ π (f r / z)².
  const double area = std::numbers::pi * std::pow(cam.fx * rad / c.z(), 2);
  EXPECT_NEAR(on_sphere, area, 0.05 * area);
}

TEST(RenderRaycast, TiltedFloorIsThePlane) {
  const auto cam = liex::cameras::lie_x_mouse_primesense<double>();
  const Background bg = Background::floor(900.0, 0.1, -0.05);
  DepthRenderer r(cam, bg, sensors::ideal(), MouseBody{}, RenderOptions{0, 0, 0, false});
  liex::DepthImage img;
  r.render(Scene{}, 1, img);
  for (int v = 0; v < cam.height; v += 37)
    for (int u = 0; u < cam.width; u += 41) {
      const Eigen::Vector3d x = cam.unproject(u, v, img(u, v));
      EXPECT_NEAR(bg.normal().dot(x), bg.offset(), 1e-3);
    }
  EXPECT_NEAR(img(int(cam.cx), int(cam.cy)), 900.0, 0.5);  // (cx, cy) = (319.5, 239.5): half a pixel off
}

TEST(RenderRaycast, NoBackgroundLeavesPixelsEmpty) {
  const auto cam = liex::cameras::lie_x_mouse_primesense<double>();
  DepthRenderer r(cam, Background::none(), sensors::ideal(), MouseBody{}, RenderOptions{0, 0, 0, false});
  Scene scene;
  scene.add(Primitive::sphere(V3(0, 0, 600), 20));
  liex::DepthImage img;
  r.render(scene, 1, img);
  EXPECT_EQ(img(0, 0), 0.0f);
  EXPECT_NEAR(img(320, 240), 580.0f, 0.05f);
}

// The bounding-box path and the full-image reference give bit-identical images.
void expect_bbox_equals_full(Species species, int poses, double reduced) {
  // The equivalence does not depend on the resolution: unoptimised builds check a smaller image.
  const RenderSetup setup = liex_render_test::test_setup(species, reduced);
  DepthRenderer fast = liex_render_test::ideal_renderer(setup, false);
  DepthRenderer full = liex_render_test::ideal_renderer(setup, true);
  RandomPoseSource source = make_pose_source(setup);
  liex::Rng rng(42);
  liex::DepthImage a, b;
  for (int i = 0; i < poses; ++i) {
    const PoseSample& s = source.sample(rng);
    fast.render(s.frame_span(), 5, a);
    full.render(s.frame_span(), 5, b);
    ASSERT_EQ(a.size(), b.size());
    std::size_t differ = 0;
    for (std::size_t k = 0; k < a.size(); ++k) differ += a.pixels()[k] != b.pixels()[k];
    EXPECT_EQ(differ, 0u) << species_name(species) << " pose " << i;
    // Every object pixel lies inside the pixel box.
    std::vector<std::uint8_t> mask;
    full.object_mask(mask);
    const liex::PixelBox& box = fast.object_box();
    std::size_t object = 0;
    for (int v = 0; v < setup.camera.height; ++v)
      for (int u = 0; u < setup.camera.width; ++u)
        if (mask[std::size_t(v) * std::size_t(setup.camera.width) + u]) {
          ++object;
          EXPECT_TRUE(box.contains(u, v));
        }
    EXPECT_GT(object, liex_render_test::kOptimised ? 50u : 3u);
  }
}

using liex_render_test::workload;
TEST(RenderRaycast, BoundingBoxEqualsFullImageFish) { expect_bbox_equals_full(Species::fish, workload(2, 1), 0.125); }
TEST(RenderRaycast, BoundingBoxEqualsFullImageMouse) { expect_bbox_equals_full(Species::mouse, workload(6, 1), 0.25); }
TEST(RenderRaycast, BoundingBoxEqualsFullImageHand) { expect_bbox_equals_full(Species::hand, workload(4, 1), 0.125); }

TEST(RenderRaycast, SceneBoxIsClippedAndEmptyOffScreen) {
  const auto cam = liex::cameras::lie_x_mouse_primesense<double>();
  Scene scene;
  scene.add(Primitive::sphere(V3(5000, 0, 800), 10));  // far outside the view
  EXPECT_TRUE(scene.screen_box(cam).empty());
  scene.add(Primitive::sphere(V3(0, 0, -100), 10));  // behind the camera: conservative whole image
  const liex::PixelBox b = scene.screen_box(cam);
  EXPECT_EQ(b, (liex::PixelBox{0, 0, cam.width, cam.height}));
}

}  // namespace
