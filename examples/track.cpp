// liex-track: per-frame estimation vs Lie-X tracking (paper Algorithm 3) on a rendered real
// trajectory. Renders every frame of a pose-sequence file (default: the mouse test track S3) with
// the species' camera and sensor model, estimates each frame independently and tracks the sequence
// with the same trained model (trained here with a preset, or loaded with --model), and reports
// both mean joint errors, the smoothed track's, re-initialisations and speed.
//
//   liex-track --species mouse --preset standard --out out/track --json out/track.json
//   liex-track --model out/mouse/model.liexmodel --test S3.txt --frames 500
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>

#include <liex/estimation/serialize.hpp>
#include <liex/skeletons.hpp>
#include <liex/tracking/lie_x_tracker.hpp>
#include <liex/tracking/smoothing.hpp>

#include "common/species_pipeline.hpp"

namespace {

struct TrackSettings {
  liex_cli::SpeciesSettings base;
  std::string species = "mouse";
  int frames = 0;  ///< first N frames of the test file (0 = all)
  int particles = 200;
  int smooth_half_window = 3;
  int track_threads = 1;
  bool cascade_base = false;
  double loss_threshold_mm = 20.0;
  liex::tracking::TrackerOptions tracker;  ///< the σ's, mode radius and initialisation below
};

template <liex::KinematicModel M>
int run(const M& model, liex::render::Species species, const TrackSettings& st) {
  namespace lp = liex::pipeline;
  using Forest = liex::learn::RandomForestRegressor<liex::PoseIndexedFeature>;
  const auto& s = st.base;
  lp::PipelineConfig c = lp::make_config(species, lp::parse_preset(s.preset));
  for (const auto& o : s.overrides) lp::apply_override(c, o);
  if (s.candidates > 0) c.estimator.candidates = s.candidates;
  c.training.threads = s.threads;
  c.training.seed = s.seed;
  c.training.quiet = s.quiet;
  const std::string name(liex::render::species_name(species));
  const auto setup = liex::render::setups::for_species(species);

  if (c.data.test_files.empty() && s.test.empty())
    throw std::invalid_argument("the " + name + " has no default test trajectory: pass one with --test");
  // The test track: every frame (tracking needs consecutive frames), optionally only the first N.
  lp::PoseList train_poses, test_poses;
  std::string source;
  auto cfg_test = c;
  cfg_test.data.test_stride = 1;
  cfg_test.data.test_frames = 0;
  liex_cli::plan_poses(model, cfg_test, s, train_poses, test_poses, source);
  if (st.frames > 0 && static_cast<int>(test_poses.samples.size()) > st.frames) {
    test_poses.samples.resize(static_cast<std::size_t>(st.frames));
    test_poses.origin.resize(static_cast<std::size_t>(st.frames));
  }
  lp::DatasetOptions dopt;
  dopt.threads = s.threads;
  dopt.quiet = s.quiet;
  dopt.seed = liex::mix_seed(s.seed ^ 0x7E57D47Aull);
  dopt.name = name + " test track";
  const auto test = lp::render_dataset(model, setup, test_poses, c.view, dopt);
  if (test.size() == 0) throw std::runtime_error("no usable rendered test frames");
  if (test.skipped > 0)
    std::fprintf(stderr, "note: %d test frames without an object are left out of the track\n", test.skipped);

  auto estimator = [&] {
    if (!s.model.empty()) return liex::load_estimator<M, Forest, Forest>(s.model, model);
    dopt.seed = liex::mix_seed(s.seed ^ 0xD47Aull);
    dopt.name = name + " train";
    const auto train = lp::render_dataset(model, setup, train_poses, c.view, dopt);
    return lp::train_lie_x(model, train, c.training, c.estimator);
  }();
  auto eo = estimator.options();
  if (s.candidates > 0) eo.candidates = s.candidates;

  liex::JointErrorOptions eval;
  const std::uint64_t test_seed = liex::mix_seed(s.seed ^ 0x1E57ull);
  const auto per_frame = lp::run_lie_x("estimation", estimator, eo, test, test_seed, eval);

  liex::tracking::TrackerOptions to = st.tracker;
  to.particles = st.particles;
  to.threads = st.track_threads;
  to.cascade_base = st.cascade_base;
  to.loss_threshold_mm = st.loss_threshold_mm;
  to.seed = liex::mix_seed(s.seed ^ 0x77ACull);
  liex::tracking::LieXTracker<M, Forest, Forest> tracker(estimator, to);
  liex::PoseSequence tracked = liex::PoseSequence::zeros(test.size(), model.num_joints());
  std::vector<Eigen::Vector3d> track_points;
  std::vector<long> segments{0};
  double seconds = 0;
  for (int f = 0; f < test.size(); ++f) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto& r = tracker.track_view(test.examples[static_cast<std::size_t>(f)].view, test.starts[static_cast<std::size_t>(f)]);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (r.initialised && f > 0) segments.push_back(f);
    for (int j = 0; j < model.num_joints(); ++j) {
      tracked.frame(f).col(j) = r.positions[static_cast<std::size_t>(j)].template cast<double>();
      track_points.push_back(tracked.frame(f).col(j));
    }
    if (!s.quiet && f % 200 == 199)
      std::fprintf(stderr, "[track] %d/%d frames (%.1f frames/s)\n", f + 1, test.size(), (f + 1) / seconds);
  }
  const auto truth = lp::truth_sequence(model, test);
  const auto track_err = liex::evaluate_joint_errors(truth, tracked, eval);
  liex::tracking::SavitzkyGolayOptions sg;
  sg.half_window = st.smooth_half_window;
  const auto smoothed_points = liex::tracking::savitzky_golay(std::span<const Eigen::Vector3d>(track_points),
                                                              model.num_joints(), sg, std::span<const long>(segments));
  liex::PoseSequence smoothed = liex::PoseSequence::zeros(test.size(), model.num_joints());
  for (int f = 0; f < test.size(); ++f)
    for (int j = 0; j < model.num_joints(); ++j)
      smoothed.frame(f).col(j) = smoothed_points[static_cast<std::size_t>(f * model.num_joints() + j)];
  const auto smooth_err = liex::evaluate_joint_errors(truth, smoothed, eval);
  // Frames/s from the depth frame: the preprocessing (object view, timed when the test set was
  // rendered) plus the tracking step.
  const double fps = lp::frames_per_second(test, seconds);
  const double ms_per_frame = lp::preprocess_ms_per_frame(test);
  const auto reinit = tracker.reinitialisations();

  std::printf("%s: %d frames of %s\n", name.c_str(), test.size(), test.origin.front().c_str());
  std::printf("per-frame estimation (K_t = %d)   %8.3f mm  %8.1f frames/s\n", eo.candidates,
              per_frame.errors.mean_joint_error_mm, per_frame.fps);
  std::printf("Lie-X tracking (K_r = %d)        %8.3f mm  %8.1f frames/s (%d thread%s)\n", st.particles,
              track_err.mean_joint_error_mm, fps, st.track_threads, st.track_threads == 1 ? "" : "s");
  std::printf("tracking, smoothed (SG ±%d)        %8.3f mm\n", st.smooth_half_window, smooth_err.mean_joint_error_mm);
  std::printf("tracking / estimation              %8.3f\n", track_err.mean_joint_error_mm / per_frame.errors.mean_joint_error_mm);
  std::printf("re-initialisations after lost tracks: %ld\n", static_cast<long>(reinit));
  std::printf("frames/s include the preprocessing (object view): %.3f ms/frame\n", ms_per_frame);

  nlohmann::ordered_json doc;
  doc["species"] = name;
  doc["frames"] = test.size();
  doc["estimation_mean_mm"] = per_frame.errors.mean_joint_error_mm;
  doc["tracking_mean_mm"] = track_err.mean_joint_error_mm;
  doc["tracking_smoothed_mean_mm"] = smooth_err.mean_joint_error_mm;
  doc["tracking_over_estimation"] = track_err.mean_joint_error_mm / per_frame.errors.mean_joint_error_mm;
  doc["reinitialisations"] = reinit;
  doc["tracking_fps"] = fps;
  doc["tracking_threads"] = st.track_threads;
  doc["estimation_fps"] = per_frame.fps;
  doc["preprocessing_ms_per_frame"] = ms_per_frame;
  doc["particles"] = st.particles;
  doc["cascade_base"] = st.cascade_base;
  doc["tracker"] = {{"rotation_sigma_rad", {to.rotation_sigma_rad.x(), to.rotation_sigma_rad.y(), to.rotation_sigma_rad.z()}},
                    {"translation_sigma_mm", {to.translation_sigma_mm.x(), to.translation_sigma_mm.y(), to.translation_sigma_mm.z()}},
                    {"weight_sigma_mm", to.weight_sigma_mm},
                    {"scale_sigma", to.scale_sigma},
                    {"mode_radius_mm", to.mode_radius_mm},
                    {"check_every", to.check_every},
                    {"check_margin_mm", to.check_margin_mm},
                    {"proposal_share", to.proposal_share},
                    {"proposal_candidates", to.proposal_candidates},
                    {"lost_frames", to.lost_frames},
                    {"init_from_candidates", to.init_from_candidates},
                    {"head_tail_check", to.head_tail_check}};
  doc["model"] = s.model.empty() ? "trained (preset " + s.preset + ")" : s.model;
  if (!s.out.empty()) {
    const std::filesystem::path out = s.out;
    std::filesystem::create_directories(out);
    std::ofstream csv(out / "track_errors.csv");
    csv << "frame,origin,estimation_mm,tracking_mm,tracking_smoothed_mm\n";
    for (int f = 0; f < test.size(); ++f)
      csv << f << ',' << test.origin[static_cast<std::size_t>(f)] << ',' << per_frame.errors.per_frame_mean_mm[static_cast<std::size_t>(f)]
          << ',' << track_err.per_frame_mean_mm[static_cast<std::size_t>(f)] << ','
          << smooth_err.per_frame_mean_mm[static_cast<std::size_t>(f)] << '\n';
    liex::LinePlot plot;
    plot.title = name + ": per-frame mean joint error, estimation vs tracking";
    plot.x_label = "frame";
    plot.y_label = "mean joint error (mm)";
    plot.y_min = 0;
    std::vector<double> x(static_cast<std::size_t>(test.size()));
    for (int f = 0; f < test.size(); ++f) x[static_cast<std::size_t>(f)] = f;
    plot.series.push_back({"per-frame estimation", x, per_frame.errors.per_frame_mean_mm, ""});
    plot.series.push_back({"Lie-X tracking", x, track_err.per_frame_mean_mm, ""});
    liex::write_svg(out / "track_errors.svg", plot);
    liex::write_pose_sequence(out / "tracked.txt", tracked);
    doc["outputs"] = {{"csv", (out / "track_errors.csv").string()}, {"plot", (out / "track_errors.svg").string()},
                      {"track", (out / "tracked.txt").string()}};
  }
  if (!s.json.empty()) liex_cli::write_json(s.json, doc);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"liex-track: per-frame estimation vs Lie-X tracking on a rendered trajectory"};
  TrackSettings st;
  st.base.preset = "standard";
  liex_cli::add_species_options(app, st.base);
  app.add_option("--species", st.species, "mouse (default), fish or hand")->check(CLI::IsMember({"mouse", "fish", "hand"}));
  // --model (a saved estimator; default: train with --preset) comes with the species options.
  app.add_option("--frames", st.frames, "track only the first N frames of the test file (0 = all)");
  app.add_option("--particles", st.particles, "K_r");
  app.add_option("--smooth", st.smooth_half_window, "Savitzky–Golay half window of the smoothed track (0 = off)");
  app.add_option("--track-threads", st.track_threads, "threads scoring the particles");
  app.add_flag("--cascade-base", st.cascade_base,
               "also run the cascade's base stages on every particle (the paper moves the base by Brownian motion only)");
  app.add_option("--loss-threshold", st.loss_threshold_mm, "best particle's predicted error (mm) above which a frame is lost");
  auto& to = st.tracker;
  std::vector<double> rot{to.rotation_sigma_rad.x(), to.rotation_sigma_rad.y(), to.rotation_sigma_rad.z()};
  std::vector<double> trans{to.translation_sigma_mm.x(), to.translation_sigma_mm.y(), to.translation_sigma_mm.z()};
  app.add_option("--rotation-sigma", rot, "per-frame Brownian σ of the base rotation about its x y z (rad)")->expected(3);
  app.add_option("--translation-sigma", trans, "per-frame Brownian σ of the base translation along its x y z (mm)")->expected(3);
  app.add_option("--weight-sigma", to.weight_sigma_mm, "σ of the particle weight π ∝ exp(−m²/2σ²) (mm)");
  app.add_option("--scale-sigma", to.scale_sigma, "per-frame σ of the log-scale step");
  app.add_option("--mode-radius", to.mode_radius_mm,
                 "estimate from the particles within this mean joint distance (mm) of the best one (0 = all, the paper's)");
  app.add_option("--check-every", to.check_every,
                 "every N frames compare the track with a full estimate; re-initialise when the metric prefers it (0 = off)");
  app.add_option("--check-margin", to.check_margin_mm, "mm by which the full estimate must be predicted better");
  app.add_option("--proposal-share", to.proposal_share,
                 "share of particles proposed around the current frame's full-estimate candidates (0 = the paper's Brownian proposal only)");
  app.add_option("--proposal-candidates", to.proposal_candidates, "K_t of the per-frame full estimates behind the proposals (default 20; at most the model's K_t, 0 = the model's)");
  app.add_option("--lost-frames", to.lost_frames, "consecutive lost frames (or failed checks) before re-initialising");
  app.add_flag("--head-tail-check", to.head_tail_check,
               "weight the particles with the model's head/tail check R_o as well (models trained with --set headtail=1)");
  bool single_init = false;
  app.add_flag("--init-from-estimate", single_init,
               "start all particles around the chosen estimate (default: spread over the K_t candidates)");
  CLI11_PARSE(app, argc, argv);
  to.rotation_sigma_rad = Eigen::Vector3d(rot[0], rot[1], rot[2]);
  to.translation_sigma_mm = Eigen::Vector3d(trans[0], trans[1], trans[2]);
  to.init_from_candidates = !single_init;
  return liex_cli::guarded_main("liex-track", [&] {
    if (st.species == "fish") return run(liex::FishSkeleton{}, liex::render::Species::fish, st);
    if (st.species == "hand") return run(liex::HandSkeleton{}, liex::render::Species::hand, st);
    return run(liex::MouseSkeleton{}, liex::render::Species::mouse, st);
  });
}
