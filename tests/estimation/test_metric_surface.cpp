// The learned metric's view of a candidate's depth. A depth-difference test reads two pixels of the
// image, so moving a candidate along the camera's axis only rescales its offsets: the metric cannot
// see how far the candidate lies in front of or behind the body. A surface-relative test (the
// observed depth behind an offset point minus the point's own depth) sees it directly. Two metrics
// trained on the same rendered mice, one with and one without surface tests, score the true pose and
// the true pose moved 4 mm along the camera axis.
#include <gtest/gtest.h>

#include <cstdio>

#include <liex/estimation/metric.hpp>
#include <liex/learn/random_forest.hpp>
#include <liex/skeletons/mouse.hpp>

#include "estimation/rendered_set.hpp"
#include "learn/mean_leaf_forest.hpp"

namespace {

using Model = liex::MouseSkeleton;
using Forest = liex::learn::RandomForestRegressor<liex::PoseIndexedFeature>;

liex::LearnedMetric<Model, Forest> train_metric(const Model& model, const liex_test::RenderedSet<Model>& train,
                                                float surface_fraction) {
  liex::MetricOptions mo;
  mo.perturbations_per_image = 16;
  mo.perturbation.translation_mm = 8.0;  // small perturbations: candidates near the truth
  mo.perturbation.rotation_rad = 0.2;
  mo.perturbation.joint_rad = 0.1;
  mo.perturbation.uniform_rotation = 0.0;
  mo.sampling.half_x = mo.sampling.half_y = 20.0f;
  mo.sampling.surface_fraction = surface_fraction;
  mo.seed = 11;
  return liex::LearnedMetric<Model, Forest>::train(model, train.examples, mo, liex_test::mean_leaf_forest(10, 12, 200, 12));
}

/// Mean over `test` of the predicted error of the truth moved `dz` mm along the camera axis minus
/// that of the truth itself.
double depth_shift_response(const Model& model, const liex::LearnedMetric<Model, Forest>& metric,
                            const liex_test::RenderedSet<Model>& test, double dz) {
  std::vector<liex::FeatureAnchor> anchors(static_cast<std::size_t>(model.num_joints()));
  double sum = 0;
  for (const auto& ex : test.examples) {
    const liex::PoseCandidate<Model> truth(model, ex.truth_params, ex.truth_scale);
    Model::Params p = ex.truth_params;
    liex::set_base_transform(model, p,
                             liex::SE3d(liex::SO3d(), Eigen::Vector3d(0.0, 0.0, dz)) * liex::base_transform(model, p));
    const liex::PoseCandidate<Model> moved(model, p, ex.truth_scale);
    EXPECT_NEAR(liex::mean_joint_distance(model, moved.frames, ex.truth), std::abs(dz), 1e-6);
    sum += static_cast<double>(metric.predict(model, ex.view, moved, anchors.data()) -
                               metric.predict(model, ex.view, truth, anchors.data()));
  }
  return sum / static_cast<double>(test.examples.size());
}

TEST(MetricSurface, SurfaceTestsSeeACandidatesDepthError) {
  const Model model;
  const auto train = liex_test::render_set(model, liex::render::Species::mouse, 200, 21, liex_test::mouse_view());
  const auto test = liex_test::render_set(model, liex::render::Species::mouse, 30, 22, liex_test::mouse_view());
  const auto plain = train_metric(model, train, 0.0f);
  const auto surface = train_metric(model, train, 0.5f);
  const double plain_far = depth_shift_response(model, plain, test, 4.0);
  const double plain_near = depth_shift_response(model, plain, test, -4.0);
  const double surface_far = depth_shift_response(model, surface, test, 4.0);
  const double surface_near = depth_shift_response(model, surface, test, -4.0);
  std::printf("predicted error of the truth moved 4 mm away / towards the camera minus the truth's: "
              "plain %.2f / %.2f mm, with surface tests %.2f / %.2f mm\n",
              plain_far, plain_near, surface_far, surface_near);
  // Measured (200 training frames, 10 trees): plain −0.04 / 0.64 mm, surface 1.23 / 1.03 mm. The
  // plain tests are not exactly blind (the offsets scale with 1 / depth), but they barely respond.
  const double plain_mean = 0.5 * (plain_far + plain_near), surface_mean = 0.5 * (surface_far + surface_near);
  EXPECT_GT(surface_far, 0.5);
  EXPECT_GT(surface_near, 0.5);
  EXPECT_GT(surface_mean, 0.9);
  EXPECT_GT(surface_mean, plain_mean + 0.6);
}

}  // namespace
