// The species pipelines' figures: the cumulative error curves (the paper's CDF plots), overlays of
// ground-truth and estimated skeletons on depth frames, and the grid of one frame's K_t candidates
// with learned and true scores (the paper's candidate figures).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <string>
#include <vector>

#include "liex/image/colorize.hpp"
#include "liex/image/draw.hpp"
#include "liex/io/png.hpp"
#include "liex/io/svg_plot.hpp"
#include "liex/pipeline/evaluation.hpp"

namespace liex::pipeline {

/// Fraction of test frames whose mean joint error ≤ d, one curve per method.
inline LinePlot cdf_plot(const std::string& title, const std::vector<const MethodResult*>& methods) {
  LinePlot plot;
  plot.title = title;
  plot.x_label = "mean joint error d (mm)";
  plot.y_label = "fraction of frames with error ≤ d";
  plot.y_min = 0;
  plot.y_max = 1;
  for (const auto* m : methods) plot.series.push_back({m->name, m->errors.distances_mm, m->errors.frac_mean_within, ""});
  return plot;
}

template <KinematicModel M, class S>
std::vector<Eigen::Vector2d> project_joints(const M& model, const PinholeCamera<S>& camera,
                                            const JointArray<M, typename M::Vector3>& p) {
  std::vector<Eigen::Vector2d> uv(static_cast<std::size_t>(model.num_joints()));
  for (int j = 0; j < model.num_joints(); ++j)
    uv[static_cast<std::size_t>(j)] = camera.template cast<double>().project(p[static_cast<std::size_t>(j)].template cast<double>());
  return uv;
}

template <KinematicModel M>
std::vector<int> parents_of(const M& model) {
  std::vector<int> p(static_cast<std::size_t>(model.num_joints()));
  for (int j = 0; j < model.num_joints(); ++j) p[static_cast<std::size_t>(j)] = model.parent(j);
  return p;
}

/// The depth image (grey, near = bright) with skeletons drawn over it, cropped to `box` (pixels)
/// and enlarged by an integer factor so small bodies stay visible.
template <KinematicModel M, class S>
RgbImage skeleton_overlay(const M& model, const DepthImage& depth, const PinholeCamera<S>& camera, PixelBox box,
                          const std::vector<std::pair<JointArray<M, typename M::Vector3>, Rgb>>& skeletons, int zoom = 1) {
  box = box.clipped(depth.width(), depth.height());
  DepthImage crop(box.width(), box.height());
  for (int v = box.v0; v < box.v1; ++v)
    for (int u = box.u0; u < box.u1; ++u) crop(u - box.u0, v - box.v0) = depth(u, v);
  ColorizeOptions co;
  co.colormap = Colormap::grey;
  const RgbImage small = colorize_depth(crop, co);
  zoom = std::max(1, zoom);
  RgbImage img(small.width() * zoom, small.height() * zoom);
  for (int v = 0; v < img.height(); ++v)
    for (int u = 0; u < img.width(); ++u) img(u, v) = small(u / zoom, v / zoom);
  const auto parents = parents_of(model);
  SkeletonStyle style;
  style.bone_thickness = 1.5;
  style.joint_radius = 2.5;
  for (const auto& [pose, colour] : skeletons) {
    auto uv = project_joints(model, camera, pose);
    for (auto& p : uv) p = (p - Eigen::Vector2d(box.u0, box.v0)) * zoom;
    draw_skeleton(img, std::span<const Eigen::Vector2d>(uv), parents, colour, style);
  }
  return img;
}

/// The pixel box of projected joint sets, grown by `margin` (fraction of its size, at least 8 px).
template <KinematicModel M, class S>
PixelBox joints_box(const M& model, const PinholeCamera<S>& camera,
                    const std::vector<JointArray<M, typename M::Vector3>>& poses, double margin = 0.35) {
  double u0 = 1e300, v0 = 1e300, u1 = -1e300, v1 = -1e300;
  for (const auto& p : poses)
    for (const auto& uv : project_joints(model, camera, p)) {
      if (!std::isfinite(uv.x()) || !std::isfinite(uv.y())) continue;
      u0 = std::min(u0, uv.x()), v0 = std::min(v0, uv.y()), u1 = std::max(u1, uv.x()), v1 = std::max(v1, uv.y());
    }
  if (u0 > u1) return {0, 0, camera.width, camera.height};
  const double m = std::max(8.0, margin * std::max(u1 - u0, v1 - v0));
  return {static_cast<int>(std::floor(u0 - m)), static_cast<int>(std::floor(v0 - m)), static_cast<int>(std::ceil(u1 + m)),
          static_cast<int>(std::ceil(v1 + m))};
}

/// One tile per candidate, ordered by predicted error (best first): the object view with the
/// candidate (yellow) and the truth (green). Writes `<stem>.png` (the grid), `<stem>.csv` (tile,
/// predicted, true error) and `<stem>.svg` (the grid with both scores printed under each tile).
template <KinematicModel M>
void write_candidate_grid(const std::filesystem::path& stem, const M& model, const DepthView& view,
                          const JointArray<M, SE3<typename M::Scalar>>& truth,
                          const std::vector<PoseCandidate<M>>& candidates, const std::vector<float>& scores) {
  const int k = static_cast<int>(candidates.size());
  std::vector<int> order(static_cast<std::size_t>(k));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return scores[static_cast<std::size_t>(a)] < scores[static_cast<std::size_t>(b)]; });
  auto truth_pos = make_joint_array<typename M::Vector3>(model, M::Vector3::Zero());
  for (int j = 0; j < model.num_joints(); ++j) truth_pos[static_cast<std::size_t>(j)] = truth[static_cast<std::size_t>(j)].translation();
  const int zoom = std::max(1, 160 / std::max(1, std::max(view.depth->width(), view.depth->height())));
  const int tw = view.depth->width() * zoom, th = view.depth->height() * zoom;
  const int cols = std::min(k, 8), rows = (k + cols - 1) / cols;
  RgbImage grid(cols * tw, rows * th, colours::white);
  std::ofstream csv(stem.string() + ".csv");
  csv << "tile,candidate,predicted_error_mm,true_error_mm\n";
  std::string svg_text;
  const PixelBox all{0, 0, view.depth->width(), view.depth->height()};
  for (int t = 0; t < k; ++t) {
    const auto& c = candidates[static_cast<std::size_t>(order[static_cast<std::size_t>(t)])];
    auto pos = make_joint_array<typename M::Vector3>(model, M::Vector3::Zero());
    for (int j = 0; j < model.num_joints(); ++j) pos[static_cast<std::size_t>(j)] = c.position(j);
    const RgbImage tile =
        skeleton_overlay(model, *view.depth, view.camera, all, {{truth_pos, colours::green}, {pos, colours::yellow}}, zoom);
    const int ox = (t % cols) * tw, oy = (t / cols) * th;
    for (int v = 0; v < tile.height(); ++v)
      for (int u = 0; u < tile.width(); ++u) grid(ox + u, oy + v) = tile(u, v);
    const double err = static_cast<double>(mean_joint_distance(model, c.frames, truth));
    const double pred = static_cast<double>(scores[static_cast<std::size_t>(order[static_cast<std::size_t>(t)])]);
    csv << t << ',' << order[static_cast<std::size_t>(t)] << ',' << pred << ',' << err << '\n';
    char label[96];
    std::snprintf(label, sizeof label, "%.1f | %.1f", pred, err);
    svg_text += "<rect x=\"" + std::to_string(ox) + "\" y=\"" + std::to_string(oy + th - 15) + "\" width=\"" +
                std::to_string(std::min(tw, 96)) + "\" height=\"15\" fill=\"white\" opacity=\"0.8\"/>\n" +
                "<text x=\"" + std::to_string(ox + 3) + "\" y=\"" + std::to_string(oy + th - 4) +
                "\" font-size=\"11\" font-family=\"sans-serif\">" + label + "</text>\n";
  }
  write_rgb_png(stem.string() + ".png", grid);
  // The SVG shows the PNG with "learned | true" error (mm) printed on each tile.
  std::ofstream svg(stem.string() + ".svg");
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" width=\""
      << grid.width() << "\" height=\"" << grid.height() << "\">\n<image x=\"0\" y=\"0\" width=\"" << grid.width()
      << "\" height=\"" << grid.height() << "\" xlink:href=\"" << stem.filename().string() << ".png\"/>\n"
      << svg_text << "</svg>\n";
}

}  // namespace liex::pipeline
