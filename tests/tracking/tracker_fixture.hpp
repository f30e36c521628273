// A tiny trained mouse model (cascade + learned metric) and rendered smooth mouse trajectories for
// the Lie-X tracker's tests and benchmark. Training follows tests/estimation/test_estimation.cpp at
// a fraction of its size so that it takes seconds, also under the sanitizers.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include <liex/estimation/estimator.hpp>
#include <liex/learn/random_forest.hpp>
#include <liex/render/setups.hpp>
#include <liex/skeletons/mouse.hpp>

#include "../estimation/rendered_set.hpp"

namespace liex_test {

using TrackModel = liex::MouseSkeleton;
using TrackForest = liex::learn::RandomForestRegressor<liex::PoseIndexedFeature>;
using TrackEstimator = liex::PoseEstimator<TrackModel, TrackForest, TrackForest>;

inline liex::ObjectViewOptions mouse_track_view() {
  liex::ObjectViewOptions o;
  o.foreground.far = static_cast<float>(liex::render::setups::mouse_floor_mm - 4.0);  // floor at 880 mm
  return o;
}

struct TinyModelSize {
  int train_images = 120, metric_images = 60;
  int initial_poses = 4, metric_candidates = 5;
  int rounds = 2, trees = 3, depth = 10, features = 40;
  int metric_trees = 6, metric_depth = 12, metric_features = 100;
};

/// Trains a small mouse estimator on rendered frames (deterministic for a seed).
inline TrackEstimator train_tiny_mouse_estimator(const TinyModelSize& size = {}, std::uint64_t seed = 11) {
  const TrackModel model;
  const auto train = render_set(model, liex::render::Species::mouse, size.train_images, seed, mouse_track_view());
  std::vector<liex::TrainingInstance<TrackModel>> instances;
  std::vector<liex::PoseCandidate<TrackModel>> init;
  liex::Rng rng(seed + 1);
  for (std::size_t e = 0; e < train.examples.size(); ++e) {
    liex::initial_poses(model, train.starts[e], size.initial_poses, rng, init);
    for (auto& c : init) instances.push_back({static_cast<int>(e), c});
  }
  liex::CascadeOptions co;
  co.rounds = size.rounds;
  co.threads = 2;
  co.seed = seed;
  liex::learn::ForestParams fp;
  fp.trees = size.trees;
  fp.threads = 2;
  fp.tree.max_depth = size.depth;
  fp.tree.candidate_features = size.features;
  fp.tree.candidate_thresholds = 8;
  auto cascade = liex::Cascade<TrackModel, TrackForest>::train(model, train.examples, instances, co, fp);

  // The metric learns from perturbed truths and the cascade's candidates on held-out images.
  const auto held_out = render_set(model, liex::render::Species::mouse, size.metric_images, seed + 2, mouse_track_view());
  std::vector<liex::TrainingInstance<TrackModel>> outputs;
  for (std::size_t e = 0; e < held_out.examples.size(); ++e) {
    liex::initial_poses(model, held_out.starts[e], size.metric_candidates, rng, init);
    for (auto& c : init) {
      cascade.apply(model, held_out.examples[e].view, c);
      outputs.push_back({static_cast<int>(e), c});
    }
  }
  liex::MetricOptions mo;
  mo.seed = seed + 3;
  liex::learn::ForestParams mp = fp;
  mp.trees = size.metric_trees;
  mp.tree.max_depth = size.metric_depth;
  mp.tree.candidate_features = size.metric_features;
  auto metric = liex::LearnedMetric<TrackModel, TrackForest>::train(model, held_out.examples, mo, mp, outputs);

  liex::EstimatorOptions eo;
  eo.candidates = 10;
  eo.view = mouse_track_view();
  return TrackEstimator(model, std::move(cascade), std::move(metric), eo);
}

/// A rendered depth sequence with the true joint positions of every frame.
struct RenderedTrack {
  std::vector<liex::DepthImage> depth;
  std::vector<liex::JointArray<TrackModel, Eigen::Vector3d>> truth;
  liex::PinholeCamera<double> camera;
};

/// A mouse walking (2.5 mm/frame along its body) and turning (0.04 rad/frame in the image plane),
/// its spine swaying (yaw ±0.15 rad), near the image centre. From frame `jump_at` on (if ≥ 0) the
/// trajectory continues from a different random pose at least 120 mm away (the object "jumps").
inline RenderedTrack render_walk(int frames, std::uint64_t seed, int jump_at = -1) {
  const TrackModel model;
  auto setup = liex::render::setups::mouse();
  auto renderer = liex::render::make_renderer(setup);
  auto source = liex::render::make_pose_source(setup);
  source.mouse.arena_half_width = 60.0;
  liex::Rng rng(seed);
  RenderedTrack out;
  out.camera = setup.camera;

  TrackModel::Params p0;
  double scale = 1.0;
  Eigen::Vector3d centre, heading;
  const auto start_segment = [&]() {
    const auto& s = source.sample(rng);
    p0 = s.params;
    scale = s.scale;
    const liex::PoseCandidate<TrackModel> c(model, p0, scale);
    centre.setZero();
    for (int j = 0; j < model.num_joints(); ++j) centre += c.position(j);
    centre /= model.num_joints();
    heading = c.position(model.num_joints() - 1) - c.position(0);
    heading.z() = 0.0;
    heading.normalize();
  };
  start_segment();
  Eigen::Vector3d travelled = Eigen::Vector3d::Zero();
  int t0 = 0;
  for (int f = 0; f < frames; ++f) {
    if (f == jump_at) {
      const Eigen::Vector3d previous = centre + travelled;
      source.mouse.arena_half_width = 180.0;
      do start_segment();
      while ((centre - previous).head<2>().norm() < 120.0);
      travelled.setZero();
      t0 = f;
    }
    const int t = f - t0;
    const liex::SO3d turn = liex::SO3d::rot_z(0.04 * t);  // about the camera's view axis (the floor normal)
    const liex::SE3d about_centre(turn, centre + travelled - turn * centre);
    TrackModel::Params p = p0;
    liex::set_base_transform(model, p, about_centre * liex::base_transform(model, p0));
    for (int j = 1; j <= 3; ++j) p(model.dof_start(j) + 1) += 0.15 * std::sin(0.3 * t + j);
    travelled += 2.5 * (turn * heading);
    const liex::PoseCandidate<TrackModel> c(model, p, scale);
    liex::DepthImage depth;
    renderer.render(std::span<const liex::SE3d>(c.frames), rng, depth);
    liex::JointArray<TrackModel, Eigen::Vector3d> truth;
    for (int j = 0; j < model.num_joints(); ++j) truth[static_cast<std::size_t>(j)] = c.position(j);
    out.depth.push_back(std::move(depth));
    out.truth.push_back(truth);
  }
  return out;
}

template <class Positions>
double mean_joint_error(const Positions& p, const liex::JointArray<TrackModel, Eigen::Vector3d>& truth) {
  double s = 0;
  for (std::size_t j = 0; j < truth.size(); ++j) s += (p[j] - truth[j]).norm();
  return s / static_cast<double>(truth.size());
}

}  // namespace liex_test
