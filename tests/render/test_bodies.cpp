// Body models over random poses: joints inside the body and its silhouette, floor contact, sizes.
#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "liex/kinematics/forward_kinematics.hpp"
#include "liex/render/pose_sampler.hpp"
#include "liex/render/setups.hpp"
#include "render_helpers.hpp"

namespace {

using namespace liex::render;

struct Coverage {
  int poses = 0, joints = 0, inside_body = 0, on_pixel = 0, near_pixel = 0, in_image = 0;
};

Coverage check_species(Species species, int poses, std::uint64_t seed) {
  const RenderSetup setup = setups::for_species(species);
  DepthRenderer r = liex_render_test::ideal_renderer(setup);
  RandomPoseSource source = make_pose_source(setup);
  liex::Rng rng(seed);
  liex::DepthImage img;
  std::vector<std::uint8_t> mask;
  Coverage c;
  for (int i = 0; i < poses; ++i) {
    const PoseSample& s = source.sample(rng);
    r.render(s.frame_span(), rng, img);
    r.object_mask(mask);
    ++c.poses;
    for (std::size_t j = 0; j < s.frames.size(); ++j) {
      const Eigen::Vector3d p = s.position(int(j));
      ++c.joints;
      c.inside_body += r.scene().contains(p.cast<float>(), 1e-3f);
      const Eigen::Vector2d uv = setup.camera.project(p);
      c.in_image += setup.camera.in_image(uv.x(), uv.y());
      c.on_pixel += liex_render_test::covered_near(mask, setup.camera, p, 0);
      c.near_pixel += liex_render_test::covered_near(mask, setup.camera, p, 1);
    }
  }
  return c;
}

// Every joint lies inside the body's primitives, so the ray through it meets the body: the pixel at
// its projection is foreground up to the rounding of the projection to a pixel centre (at most a
// half-pixel offset, which matters only for the thinnest parts, e.g. the fish's tail tip).
void expect_joints_inside(Species species, int poses) {
  const Coverage c = check_species(species, poses, 11);
  SCOPED_TRACE(std::string(species_name(species)));
  EXPECT_EQ(c.inside_body, c.joints);
  EXPECT_EQ(c.in_image, c.joints);
  EXPECT_EQ(c.near_pixel, c.joints);
  EXPECT_GE(c.on_pixel, c.joints - c.joints / 200);
}

using liex_render_test::workload;
TEST(RenderBodies, FishJointsInsideSilhouette) { expect_joints_inside(Species::fish, workload(60, 3)); }
TEST(RenderBodies, MouseJointsInsideSilhouette) { expect_joints_inside(Species::mouse, workload(200, 10)); }
TEST(RenderBodies, HandJointsInsideSilhouette) { expect_joints_inside(Species::hand, workload(100, 3)); }

TEST(RenderBodies, PoseParametersReproduceTheFrames) {
  const RenderSetup setup = setups::mouse();
  RandomPoseSource source = make_pose_source(setup);
  liex::Rng rng(3);
  for (int i = 0; i < 20; ++i) {
    const PoseSample& s = source.sample(rng);
    const liex::MouseSkeleton model(s.scale);
    const liex::MouseSkeleton::Params params = s.params;
    std::array<liex::SE3d, 5> frames;
    liex::forward_kinematics(model, params, std::span<liex::SE3d>(frames));
    for (int j = 0; j < 5; ++j) EXPECT_LT((frames[j].translation() - s.position(j)).norm(), 1e-9);
    EXPECT_GE(s.scale, source.mouse.scale.lo);
    EXPECT_LE(s.scale, source.mouse.scale.hi);
  }
}

TEST(RenderBodies, MouseStandsOnTheFloorFacingUp) {
  const RenderSetup setup = setups::mouse();
  RandomPoseSource source = make_pose_source(setup);
  liex::Rng rng(5);
  Scene scene;
  for (int i = 0; i < liex_render_test::workload(50, 15); ++i) {
    const PoseSample& s = source.sample(rng);
    scene.clear();
    build_body(setup.body, s.frame_span(), scene);
    float lowest = -1e9f, highest = 1e9f;
    for (const Primitive& p : scene.primitives()) {
      lowest = std::max(lowest, p.support(Eigen::Vector3f::UnitZ()));
      highest = std::min(highest, -p.support(-Eigen::Vector3f::UnitZ()));
    }
    EXPECT_NEAR(lowest, setups::mouse_floor_mm - source.mouse.floor_gap, 1e-2);
    // A mouse is 20–50 mm tall from the floor (a rearing one more).
    EXPECT_GT(setups::mouse_floor_mm - highest, 15.0);
    EXPECT_LT(setups::mouse_floor_mm - highest, 110.0);
    // The dorsal axis (frame z) of the base points toward the camera (−z) in a top view.
    EXPECT_LT((s.frames[0].so3() * Eigen::Vector3d::UnitZ()).z(), 0.0);
  }
}

TEST(RenderBodies, MouseTailRunsBackFromTheRootToTheFloor) {
  const RenderSetup setup = setups::mouse();
  RandomPoseSource source = make_pose_source(setup);
  MouseBodyParams with_tail;
  with_tail.tail = true;
  with_tail.tail_floor_mm = static_cast<float>(setups::mouse_floor_mm);
  EXPECT_FALSE(MouseBodyParams{}.tail);  // the paper's body by default
  liex::Rng rng(8);
  Scene plain, tailed;
  for (int i = 0; i < liex_render_test::workload(30, 10); ++i) {
    const PoseSample& s = source.sample(rng);
    plain.clear();
    tailed.clear();
    build_body(setup.body, s.frame_span(), plain);
    build_body(BodyModel{MouseBody(with_tail)}, s.frame_span(), tailed);
    ASSERT_EQ(tailed.primitives().size(), plain.primitives().size() + 2);
    float lowest = -1e9f;
    for (const Primitive& p : tailed.primitives()) lowest = std::max(lowest, p.support(Eigen::Vector3f::UnitZ()));
    EXPECT_NEAR(lowest, setups::mouse_floor_mm, 1e-2);  // the tail lies on the floor
    // A point of the lying part: level behind the root, away from joint 1, just above the floor.
    Eigen::Vector3d back = s.position(0) - s.position(1);
    back.z() = 0;
    Eigen::Vector3d on_tail = s.position(0) + (with_tail.tail_drop_mm + 0.5 * with_tail.tail_lie_mm) * back.normalized();
    on_tail.z() = setups::mouse_floor_mm - 0.5;
    EXPECT_FALSE(plain.contains(on_tail.cast<float>(), 1e-3f));
    // (Within the tail's radius: the lying part starts where the sloping part meets the floor.)
    EXPECT_TRUE(tailed.contains(on_tail.cast<float>(), 1.0f)) << "pose " << i;
  }
}

TEST(RenderBodies, FishSizeAndWidthMatchTheProfile) {
  // A straight 30 mm fish seen from above: its silhouette is ≈ 30 + 2·0.5 mm long and 2·1.95 mm wide.
  const RenderSetup setup = setups::fish();
  DepthRenderer r = liex_render_test::ideal_renderer(setup);
  const liex::FishSkeleton model(1.0);
  liex::FishSkeleton::Params params = liex::FishSkeleton::Params::Zero();
  liex::set_base_transform(model, params,
                           liex::SE3d(liex::SO3d::rot_x(std::numbers::pi), Eigen::Vector3d(0, 15, 440)));
  std::array<liex::SE3d, 21> frames;
  liex::forward_kinematics(model, params, std::span<liex::SE3d>(frames));
  liex::DepthImage img;
  r.render(std::span<const liex::SE3d>(frames), 1, img);
  std::vector<std::uint8_t> mask;
  r.object_mask(mask);
  int umin = 9999, umax = -1, vmin = 9999, vmax = -1;
  for (int v = 0; v < img.height(); ++v)
    for (int u = 0; u < img.width(); ++u)
      if (mask[std::size_t(v) * 1024 + u]) {
        umin = std::min(umin, u), umax = std::max(umax, u), vmin = std::min(vmin, v), vmax = std::max(vmax, v);
      }
  const double px_per_mm = setup.camera.fx / 440.0;
  EXPECT_NEAR((vmax - vmin + 1) / px_per_mm, 31.0, 0.6);   // length along the image's v axis
  EXPECT_NEAR((umax - umin + 1) / px_per_mm, 3.9, 0.4);    // widest part (the head)
  // Relief: the back is ≈ 2.75 mm above the midline at its deepest section (s = 0.38).
  const int v38 = int(std::lround(setup.camera.project(Eigen::Vector3d(0, 15 - 0.38 * 30, 440)).y()));
  EXPECT_NEAR(img(int(std::lround(setup.camera.cx)), v38), 440.0 - 2.75, 0.1);
}

TEST(RenderBodies, HandPalmAndFingerWidths) {
  // Home hand (flat, palm toward the camera) at 600 mm: finger widths ≈ 2 × 6.6–9 mm.
  const RenderSetup setup = setups::hand();
  DepthRenderer r = liex_render_test::ideal_renderer(setup);
  const liex::HandSkeleton model(1.0);
  liex::HandSkeleton::Params params = liex::HandSkeleton::Params::Zero();
  liex::set_base_transform(model, params,
                           liex::SE3d(liex::SO3d::rot_x(std::numbers::pi), Eigen::Vector3d(0, 0, 600)));
  std::array<liex::SE3d, 23> frames;
  liex::forward_kinematics(model, params, std::span<liex::SE3d>(frames));
  liex::DepthImage img;
  r.render(std::span<const liex::SE3d>(frames), 1, img);
  // Depth at the palm joint: the palm surface is ≈ 11 mm in front of it.
  const Eigen::Vector2d palm = setup.camera.project(frames[0].translation());
  EXPECT_NEAR(img(int(std::lround(palm.x())), int(std::lround(palm.y()))), 600.0 - 11.0, 1.0);
  // At the middle finger's pip joint the surface is 8.2·1.04 mm in front.
  const Eigen::Vector2d pip = setup.camera.project(frames[12].translation());
  EXPECT_NEAR(img(int(std::lround(pip.x())), int(std::lround(pip.y()))), 600.0 - 8.2 * 1.04, 0.3);
}

}  // namespace
