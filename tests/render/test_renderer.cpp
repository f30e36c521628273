// DepthRenderer: determinism, seeds, the forward-kinematics entry point, the noise region, and
// real BII sequences rendered through pose fitting.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "common/test_data.hpp"
#include "liex/io/pose_sequence.hpp"
#include "liex/render/depth_renderer.hpp"
#include "liex/render/pose_sampler.hpp"
#include "liex/render/sequence_source.hpp"
#include "liex/render/setups.hpp"
#include "render_helpers.hpp"

namespace {

using namespace liex::render;

std::size_t count_differences(const liex::DepthImage& a, const liex::DepthImage& b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) n += a.pixels()[i] != b.pixels()[i];
  return n;
}

class RendererSpecies : public ::testing::TestWithParam<Species> {};

TEST_P(RendererSpecies, SameSeedSameImageDifferentSeedDifferentImage) {
  const RenderSetup setup = liex_render_test::test_setup(GetParam());
  const RenderOptions opt = liex_render_test::test_options();
  DepthRenderer r1 = make_renderer(setup, opt), r2 = make_renderer(setup, opt);
  RandomPoseSource source = make_pose_source(setup);
  liex::Rng pose_rng(17);
  const PoseSample s = source.sample(pose_rng);
  liex::DepthImage a, b, c;
  r1.render(s.frame_span(), 1234, a);
  r2.render(s.frame_span(), 1234, b);
  EXPECT_EQ(count_differences(a, b), 0u);
  // The same renderer again (after another frame) gives the same image for the same seed.
  r1.render(s.frame_span(), 99, c);
  r1.render(s.frame_span(), 1234, c);
  EXPECT_EQ(count_differences(a, c), 0u);
  // Another seed changes the noise on the object (and the background bank choice).
  r1.render(s.frame_span(), 1235, c);
  EXPECT_GT(count_differences(a, c), 100u);
  // Rng& overload: the same engine state gives the same image.
  liex::Rng g1(5), g2(5);
  r1.render(s.frame_span(), g1, a);
  r2.render(s.frame_span(), g2, b);
  EXPECT_EQ(count_differences(a, b), 0u);
}

TEST_P(RendererSpecies, NoisyImageFollowsTheCleanOne) {
  const RenderSetup setup = liex_render_test::test_setup(GetParam());
  DepthRenderer r = make_renderer(setup, liex_render_test::test_options());
  RandomPoseSource source = make_pose_source(setup);
  liex::Rng rng(8);
  liex::DepthImage img, clean;
  std::vector<std::uint8_t> mask;
  for (int i = 0; i < liex_render_test::workload(5, 2); ++i) {
    r.render(source.sample(rng).frame_span(), rng, img);
    r.clean_depth(clean);
    r.object_mask(mask);
    std::size_t obj = 0, valid = 0;
    double err2 = 0;
    for (std::size_t k = 0; k < img.size(); ++k) {
      if (!mask[k]) continue;
      ++obj;
      if (img.pixels()[k] <= 0) continue;
      ++valid;
      const double e = img.pixels()[k] - clean.pixels()[k];
      err2 += e * e;
    }
    ASSERT_GT(obj, 20u);
    EXPECT_GT(double(valid) / double(obj), 0.6);  // most of the object is measured
    EXPECT_LT(std::sqrt(err2 / double(valid)), GetParam() == Species::fish ? 1.0 : 8.0);
    // The fresh-noise region covers the object's box.
    const liex::PixelBox& box = r.object_box();
    const liex::PixelBox& reg = r.noise_region();
    EXPECT_TRUE(reg.u0 <= box.u0 && reg.v0 <= box.v0 && reg.u1 >= box.u1 && reg.v1 >= box.v1);
  }
}

TEST_P(RendererSpecies, BankedAndFreshNoiseAgreeOnTheObject) {
  // Inside the noise region both modes draw the same noise from the same engine state, except for the
  // bank index draw; statistics agree.
  const RenderSetup setup = liex_render_test::test_setup(GetParam());
  RenderOptions fresh_opt;
  fresh_opt.noise_bank_size = 0;
  DepthRenderer banked = make_renderer(setup, liex_render_test::test_options()), fresh = make_renderer(setup, fresh_opt);
  RandomPoseSource source = make_pose_source(setup);
  liex::Rng rng(21);
  const PoseSample s = source.sample(rng);
  liex::DepthImage a, b;
  banked.render(s.frame_span(), 3, a);
  fresh.render(s.frame_span(), 3, b);
  std::vector<std::uint8_t> mask;
  banked.object_mask(mask);
  std::size_t va = 0, vb = 0, n = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (mask[k]) ++n, va += a.pixels()[k] > 0, vb += b.pixels()[k] > 0;
  EXPECT_NEAR(double(va) / double(n), double(vb) / double(n), 0.1);
}

std::string species_test_name(const ::testing::TestParamInfo<Species>& param) {
  return std::string(species_name(param.param));
}
INSTANTIATE_TEST_SUITE_P(AllSpecies, RendererSpecies, ::testing::Values(Species::fish, Species::mouse, Species::hand),
                         species_test_name);

TEST(RenderRenderer, ForwardKinematicsEntryPointMatchesFrames) {
  const RenderSetup setup = liex_render_test::test_setup(Species::mouse);
  DepthRenderer r = make_renderer(setup, liex_render_test::test_options());
  RandomPoseSource source = make_pose_source(setup);
  liex::Rng rng(4);
  const PoseSample s = source.sample(rng);
  const liex::MouseSkeleton model(s.scale);
  const liex::MouseSkeleton::Params params = s.params;
  liex::DepthImage a, b, c;
  liex::Rng g1(77), g2(77), g3(77);
  r.render(model, params, g1, a);
  r.render(s.frame_span(), g2, b);
  EXPECT_EQ(count_differences(a, b), 0u);
  r.render(model, liex::MousePose(params), g3, c);
  EXPECT_EQ(count_differences(a, c), 0u);
}

TEST(RenderRenderer, RepeatedFramesReuseTheBuffers) {
  const RenderSetup setup = liex_render_test::test_setup(Species::mouse);
  DepthRenderer r = make_renderer(setup, liex_render_test::test_options());
  RandomPoseSource source = make_pose_source(setup);
  liex::Rng rng(6);
  liex::DepthImage img;
  r.render(source.sample(rng).frame_span(), rng, img);
  const float* data = img.data();
  const std::size_t capacity = r.scene().primitives().size();
  for (int i = 0; i < liex_render_test::workload(20, 5); ++i) r.render(source.sample(rng).frame_span(), rng, img);
  EXPECT_EQ(img.data(), data);  // the output was not reallocated
  EXPECT_EQ(r.scene().size(), capacity);
  // The previous object is erased: an empty scene gives the (banked) background only.
  r.render(Scene{}, 1, img);
  std::size_t far = 0;
  for (float z : img.pixels()) far += z == 0.0f || z > 860.0f;
  EXPECT_EQ(far, img.size());
}

// Real BII trajectories, fitted to the skeleton and rendered as the real cameras saw them.
// The body is centred on the spine: the pixels `reach` px around each of the joints [first, last]
// are all covered (the trunk is wider than that) and the surface lies at most `relief` mm above them.
struct Centring {
  int first, last, reach;
  double relief;
};

template <class Model>
void render_real(Species species, const char* file, const Model& model, double to_mm, Centring centring) {
  LIEX_REQUIRE_DATA(file);
  const liex::PoseSequence seq = liex::read_pose_sequence(liex_test::data_dir() / file);
  ASSERT_TRUE(looks_like_bii(seq));
  SequenceOptions opt;
  opt.to_mm = to_mm;
  FittedSequenceSource<Model> source(species, model, seq, opt);
  const RenderSetup setup = setups::for_species(species);
  DepthRenderer r = liex_render_test::ideal_renderer(setup);
  liex::DepthImage img;
  std::vector<std::uint8_t> mask;
  int joints = 0, covered = 0;
  const int step = std::max(1, seq.frames / liex_render_test::workload(25, 5));
  for (int f = 0; f < seq.frames; f += step) {
    const PoseSample& s = source.fit(f);
    EXPECT_LT(source.last_fit().rms_residual, 0.05 * model.total_length() * s.scale) << file << " frame " << f;
    r.render(s.frame_span(), 1, img);
    r.object_mask(mask);
    for (std::size_t j = 0; j < s.frames.size(); ++j) {
      const Eigen::Vector2d uv = setup.camera.project(s.position(int(j)));
      ASSERT_TRUE(setup.camera.in_image(uv.x(), uv.y())) << file << " frame " << f << " joint " << j;
      ++joints;
      covered += liex_render_test::covered_near(mask, setup.camera, s.position(int(j)), 1);
      // In front of the background: above the floor / tank bottom.
      EXPECT_LT(s.position(int(j)).z(), setup.background.depth_at(setup.camera, uv.x(), uv.y()));
      if (int(j) < centring.first || int(j) > centring.last) continue;
      const Eigen::Vector3d p = s.position(int(j));
      const Eigen::Vector2d c = setup.camera.project(p);
      const double reach = centring.reach;
      for (const Eigen::Vector2d& o : {Eigen::Vector2d(reach, 0), Eigen::Vector2d(-reach, 0), Eigen::Vector2d(0, reach),
                                       Eigen::Vector2d(0, -reach)}) {
        const Eigen::Vector2d q = c + o;
        const std::size_t i = std::size_t(std::lround(q.y())) * std::size_t(setup.camera.width) + std::size_t(std::lround(q.x()));
        EXPECT_TRUE(mask[i]) << file << " frame " << f << " joint " << j << " offset " << o.transpose();
      }
      const float above = float(p.z()) - img(int(std::lround(c.x())), int(std::lround(c.y())));
      EXPECT_GT(above, 0.0f);
      // The relief bound holds where the spine is level (a pitched body is deeper along the ray).
      const std::size_t k = j + 1 < s.frames.size() ? j : j - 1;
      const Eigen::Vector3d bone = s.position(int(k) + 1) - s.position(int(k));
      if (std::abs(bone.z()) < 0.25 * bone.norm()) {
        EXPECT_LT(above, centring.relief) << file << " frame " << f << " joint " << j;
      }
    }
  }
  EXPECT_EQ(covered, joints);
}

TEST(RenderRenderer, RealFishTracksRenderInView) {
  // Trunk half width ≥ 1.3 mm ≈ 8 px at 440 mm for joints 1–11; relief ≤ 2.75 mm.
  render_real(Species::fish, "bii/fish/S3.txt", liex::FishSkeleton(), liex::fish_units_to_mm, {1, 11, 4, 3.5});
}
TEST(RenderRenderer, RealMouseTracksRenderInView) {
  // Half width ≥ 9 mm ≈ 5 px at 850 mm for joints 0–3; the spine lies ≈ 4.3 mm (× size ≤ 1.16) under
  // the back, a little more along the slanted rays (≤ 16° off axis) over a bone pitched ≤ 14°.
  render_real(Species::mouse, "bii/mouse/S1.txt", liex::MouseSkeleton(), 1.0, {0, 3, 3, 9.0});
}

}  // namespace
