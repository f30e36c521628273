// liex-hand on a real frame: the trained estimator on NYU test frame 1 (nyu/depth_1_0000001.png,
// labelled by line 1 of nyu/nyu_test_groundtruth_label_first200.txt), scored on the NYU 14 joints
// with the community protocol (uvd → xyz with the NYU Kinect intrinsics, mean 3D distance).
#pragma once

#include <filesystem>
#include <optional>

#include <liex/estimation/estimator.hpp>
#include <liex/eval/joint_error.hpp>
#include <liex/io/data_dir.hpp>
#include <liex/io/png.hpp>
#include <liex/io/pose_sequence.hpp>
#include <liex/pipeline/figures.hpp>
#include <liex/skeletons/hand.hpp>

namespace liex_cli {

struct NyuFrameResult {
  double mean_joint_error_mm = 0;   ///< over the NYU 14 joints
  float predicted_error_mm = 0;     ///< R_m's prediction for the returned pose
  int object_pixels = 0;            ///< pixels the foreground extraction kept
};

/// Estimates NYU test frame 1 with `estimator` (nullopt when the real data is absent). The real
/// frame holds the person behind the hand (≈ 900–1100 mm, inside the rendered set-up's depth cut),
/// so the object is taken as the nearest 100 mm of depth (Preprocess.NyuFrameBaseStartNearPalm).
/// With `out` non-empty, writes out/nyu_frame1.png: the depth with the estimated skeleton (yellow).
template <class Estimator>
std::optional<NyuFrameResult> estimate_nyu_frame1(const Estimator& estimator, const liex::HandSkeleton& model,
                                                  const std::filesystem::path& out) {
  const auto dir = liex::default_data_dir() / "nyu";
  const auto png = dir / "depth_1_0000001.png", labels_file = dir / "nyu_test_groundtruth_label_first200.txt";
  if (!std::filesystem::exists(png) || !std::filesystem::exists(labels_file)) return std::nullopt;
  const auto depth = liex::read_depth_png_nyu(png);
  const auto camera = liex::cameras::nyu_kinect<double>();
  const auto labels = liex::uvd_to_xyz(liex::read_pose_sequence(labels_file, 14), camera);
  liex::ObjectViewOptions view_options = estimator.options().view;
  view_options.foreground.background_at_or_above = 2000.0f;
  view_options.foreground.band_from_nearest = 100.0f;
  liex::EstimatorWorkspace<liex::HandSkeleton> ws;
  Eigen::Vector3d start;
  const liex::DepthView view = liex::make_object_view(depth, camera, view_options, ws.view, start);
  liex::Rng rng = liex::make_stream(1, 0);
  const auto r = estimator.estimate_view(view, start, rng, ws);
  NyuFrameResult result;
  result.object_pixels = ws.view.foreground.pixel_count;
  result.predicted_error_mm = r.predicted_error_mm;
  // The protocol's evaluation (liex-eval's) of this one frame: estimate and label in NYU order.
  const auto& nyu = liex::HandTopology::nyu14;
  auto truth = liex::PoseSequence::zeros(1, static_cast<int>(nyu.size())), estimate = truth;
  for (std::size_t k = 0; k < nyu.size(); ++k) {
    truth.frame(0).col(static_cast<Eigen::Index>(k)) = labels.joint(0, static_cast<int>(k));
    estimate.frame(0).col(static_cast<Eigen::Index>(k)) = r.positions[static_cast<std::size_t>(nyu[k])];
  }
  result.mean_joint_error_mm = liex::evaluate_joint_errors(truth, estimate).mean_joint_error_mm;
  if (!out.empty()) {
    const auto box = liex::pipeline::joints_box(model, camera, {r.positions});
    liex::write_rgb_png(out / "nyu_frame1.png",
                        liex::pipeline::skeleton_overlay(model, depth, camera, box, {{r.positions, liex::colours::yellow}}, 2));
  }
  return result;
}

}  // namespace liex_cli
