// Initial poses (paper "Preprocessing & Initial Poses", SPEC §3).
//
// Every initial pose is the home pose (bones straight along +y, object z toward the camera) placed at
// the object's start location, turned in the image plane by α ~ U(−π, π) and scaled by
// s ~ U[0.9, 1.1]. Two documented refinements of the paper's wording: the K angles are stratified
// (α_k = −π + (k + u_k)·2π/K, u_k ~ U(0, 1)), which covers the circle evenly for small K; and the
// skeleton is placed so that its home centroid — not the base joint — sits at the start location
// (the centre of the object's point cloud at its mean depth), since the base of the fish and mouse
// skeletons is at one end of the body.
#pragma once

#include <cmath>
#include <numbers>
#include <vector>

#include "liex/estimation/candidate.hpp"
#include "liex/estimation/scale_from_area.hpp"
#include "liex/util/random.hpp"

namespace liex {

struct InitialPoseOptions {
  double scale_min = 0.9, scale_max = 1.1;  ///< relative to the model's scale
  bool stratified_angles = true;
  bool centre_skeleton = true;              ///< place the home centroid (not the base) at the start
  /// Odd-numbered candidates are turned over (rotated by π about the home pose's long axis y), so
  /// both faces of a flat object are tried — the hand shows the camera its palm or its back.
  bool both_faces = false;
  /// Beyond the paper: > 0 centres the scales on the frame's estimate from the object's area,
  /// ŝ = √A / area_scale (scale_from_area.hpp; the calibration k, mm per unit scale, is measured on
  /// the training views). 0: on the model's scale, as the paper.
  double area_scale = 0;
};

/// camera_R_object of the home pose seen from above: object z toward the camera (camera z away).
template <class S>
SO3<S> top_view_orientation() {
  return SO3<S>::rot_x(static_cast<S>(std::numbers::pi));
}

/// The home pose of `model` with base orientation R = top_view·rot_z(α), scale s, and the start point.
template <KinematicModel M>
PoseCandidate<M> place_home_pose(const M& model, const typename M::Vector3& start, double alpha, double scale,
                                 bool centre_skeleton, bool turned_over = false) {
  using S = typename M::Scalar;
  SO3<S> r = top_view_orientation<S>() * SO3<S>::rot_z(static_cast<S>(alpha));
  if (turned_over) r = r * SO3<S>::rot_y(static_cast<S>(std::numbers::pi));
  typename M::Vector3 centroid = M::Vector3::Zero();
  if (centre_skeleton) {
    PoseCandidate<M> home(model, zero_params(model), static_cast<S>(scale));
    for (int j = 0; j < model.num_joints(); ++j) centroid += home.position(j);
    centroid /= static_cast<S>(model.num_joints());
  }
  typename M::Params p = zero_params(model);
  set_base_transform(model, p, SE3<S>(r, start - r * centroid));
  return PoseCandidate<M>(model, p, static_cast<S>(scale));
}

/// K initial poses at `start` (camera frame, mm), written into `out` (resized to K), with scales
/// centre·U[scale_min, scale_max] (centre ≤ 0: the model's scale; o.area_scale is not used here).
template <KinematicModel M>
void initial_poses(const M& model, const typename M::Vector3& start, int k, Rng& rng, std::vector<PoseCandidate<M>>& out,
                   const InitialPoseOptions& o = {}, double centre = 0) {
  if (!(centre > 0)) centre = static_cast<double>(model.scale());
  out.resize(static_cast<std::size_t>(k));
  const double two_pi = 2.0 * std::numbers::pi;
  for (int i = 0; i < k; ++i) {
    const double u = uniform01(rng);
    const double alpha = o.stratified_angles ? -std::numbers::pi + (i + u) * two_pi / k : -std::numbers::pi + u * two_pi;
    const double s = centre * (o.scale_min + uniform01(rng) * (o.scale_max - o.scale_min));
    out[static_cast<std::size_t>(i)] = place_home_pose(model, start, alpha, s, o.centre_skeleton, o.both_faces && i % 2 == 1);
  }
}

/// The initial poses of an object view: as above, centred on the view's area scale when
/// o.area_scale > 0 (the estimator and the training use this form).
template <KinematicModel M>
void initial_poses(const M& model, const DepthView& view, const typename M::Vector3& start, int k, Rng& rng,
                   std::vector<PoseCandidate<M>>& out, const InitialPoseOptions& o) {
  initial_poses(model, start, k, rng, out, o, area_scale_estimate(view, o.area_scale, static_cast<double>(model.scale())));
}

}  // namespace liex
