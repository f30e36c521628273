// liex-eval: compares a pose prediction file with a ground-truth file the way the hand-pose
// community does (mean joint error, per-joint errors, cumulative max/mean error curves).
#include <cstdio>

#include <liex/eval/joint_error.hpp>
#include <liex/io/svg_plot.hpp>

#include "common/cli.hpp"
#include "common/report_json.hpp"

int main(int argc, char** argv) {
  CLI::App app{"liex-eval: 3D joint error of a pose prediction file against ground truth.\n"
               "Files hold one frame per line, J x 3 values: x y z in mm (--format xyz) or u v d "
               "(pixels, pixels, mm; --format uvd, converted with --intrinsics)."};
  std::string gt_path, pred_path, format = "xyz", intrinsics = "588.03,-587.07,320,240", joints_text, json_path,
                                  plot_path;
  double max_distance = 80;
  app.add_option("--gt", gt_path, "ground-truth pose file")->required()->check(CLI::ExistingFile);
  app.add_option("--pred", pred_path, "predicted pose file")->required()->check(CLI::ExistingFile);
  app.add_option("--format", format, "xyz (mm) or uvd (pixels + depth mm)")
      ->check(CLI::IsMember({"xyz", "uvd"}))
      ->capture_default_str();
  app.add_option("--intrinsics", intrinsics, "fx,fy,cx,cy for --format uvd (default: the NYU protocol's)")
      ->capture_default_str();
  app.add_option("--joints", joints_text, "comma-separated 0-based joint indices to evaluate (default: all)");
  app.add_option("--max-distance", max_distance, "range of the cumulative curves in mm")->capture_default_str();
  app.add_option("--json", json_path, "write the numbers as JSON here");
  app.add_option("--plot", plot_path, "write the cumulative curves as an SVG plot here");
  CLI11_PARSE(app, argc, argv);

  return liex_cli::guarded_main("liex-eval", [&] {
    auto gt = liex::read_pose_sequence(gt_path);
    auto pred = liex::read_pose_sequence(pred_path);
    if (format == "uvd") {
      const auto k = liex_cli::parse_list<double>(intrinsics, "--intrinsics");
      if (k.size() != 4) throw std::invalid_argument("--intrinsics needs fx,fy,cx,cy (got " + intrinsics + ")");
      liex::PinholeCamera<double> cam;
      cam.fx = k[0], cam.fy = k[1], cam.cx = k[2], cam.cy = k[3];
      gt = liex::uvd_to_xyz(gt, cam);
      pred = liex::uvd_to_xyz(pred, cam);
    }
    liex::JointErrorOptions options;
    if (!joints_text.empty()) options.joints = liex_cli::parse_list<int>(joints_text, "--joints");
    options.max_distance_mm = max_distance;
    const auto r = liex::evaluate_joint_errors(gt, pred, options);

    std::printf("frames                 %d\n", r.frames);
    std::printf("joints per frame       %d\n", r.joints);
    std::printf("mean joint error (mm)  %.4f\n", r.mean_joint_error_mm);
    std::printf("per joint (mm)        ");
    for (double e : r.per_joint_mm) std::printf(" %.2f", e);
    std::printf("\n  d (mm)   frames with max error <= d   frames with mean error <= d\n");
    for (std::size_t i = 0; i < r.distances_mm.size(); i += 10)
      std::printf("  %6.0f   %26.3f   %27.3f\n", r.distances_mm[i], r.frac_max_within[i], r.frac_mean_within[i]);

    if (!json_path.empty()) {
      liex_cli::write_json(json_path, liex_cli::error_report_json(r));
    }
    if (!plot_path.empty()) {
      liex::LinePlot plot;
      plot.title = "Cumulative joint error (" + std::to_string(r.frames) + " frames)";
      plot.x_label = "distance d (mm)";
      plot.y_label = "fraction of frames within d";
      plot.y_min = 0, plot.y_max = 1;
      plot.series.push_back({"max joint error <= d", r.distances_mm, r.frac_max_within, ""});
      plot.series.push_back({"mean joint error <= d", r.distances_mm, r.frac_mean_within, ""});
      liex::write_svg(plot_path, plot);
    }
    return 0;
  });
}
