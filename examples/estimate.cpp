// liex-estimate: estimates skeletal poses for a directory of depth PNGs with a saved estimator.
//
//   liex-estimate --model FILE --input DIR --camera PRESET|fx,fy,cx,cy --output FILE
//                 [--csv PATH] [--format auto|depth16|nyu] [--threads N] [--seed S] [--quiet]
//
// The model file (an "estimator" model file, liex/estimation/serialize.hpp) names its skeleton; the
// fish, mouse or hand skeleton is chosen from it, at the scale recorded in the file. Every *.png of
// DIR is estimated in file-name order: 16-bit millimetre PNGs or NYU packed RGB (auto-detected from
// the header unless --format says). The output is a pose-sequence file (liex/io/pose_sequence.hpp)
// of the estimated joint positions (camera frame, mm), one line per PNG; the CSV has one row per PNG:
// `frame,file,predicted_error_mm,status` with status `ok`, or `no_object` for a frame without an
// object (its joints are NaN, its predicted error `nan`). Frame f's initial poses come from the
// random stream make_stream(seed, f), so the results do not depend on --threads (which runs the
// candidates of a frame in parallel). Progress goes to stderr unless --quiet.
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <liex/estimation/serialize.hpp>
#include <liex/io/png.hpp>
#include <liex/io/pose_sequence.hpp>
#include <liex/skeletons/fish.hpp>
#include <liex/skeletons/hand.hpp>
#include <liex/skeletons/mouse.hpp>

#include "common/cli.hpp"

namespace {

using Forest = liex::learn::RandomForestRegressor<liex::PoseIndexedFeature>;
using Ferns = liex::learn::RandomFernRegressor<liex::PoseIndexedFeature>;

struct Args {
  std::string model, input, camera, output, csv, format = "auto", select;
  double consensus = 0.25;
  double consensus_radius = liex::EstimatorOptions{}.consensus_radius;
  int threads = 1;
  std::uint64_t seed = 1;
  bool quiet = false;
};

struct Camera {
  liex::PinholeCamera<double> intrinsics;
  bool preset = false;  ///< a preset fixes the image size
};

Camera parse_camera(const std::string& text) {
  const std::pair<const char*, liex::PinholeCamera<double>> presets[] = {
      {"nyu-kinect", liex::cameras::nyu_kinect<double>()},
      {"lie-x-mouse-primesense", liex::cameras::lie_x_mouse_primesense<double>()},
      {"lie-x-fish-raytrix", liex::cameras::lie_x_fish_raytrix<double>()},
  };
  for (const auto& [name, cam] : presets)
    if (text == name) return {cam, true};
  if (text.find(',') == std::string::npos) {
    std::string names;
    for (const auto& p : presets) names += std::string(names.empty() ? "" : ", ") + p.first;
    throw std::invalid_argument("--camera: unknown preset '" + text + "' (presets: " + names + "; or fx,fy,cx,cy)");
  }
  const auto k = liex_cli::parse_list<double>(text, "--camera");
  if (k.size() != 4) throw std::invalid_argument("--camera needs a preset or fx,fy,cx,cy (got '" + text + "')");
  for (double v : k)
    if (!std::isfinite(v)) throw std::invalid_argument("--camera: non-finite intrinsics '" + text + "'");
  if (k[0] == 0.0 || k[1] == 0.0) throw std::invalid_argument("--camera: fx and fy must be non-zero");
  return {{k[0], k[1], k[2], k[3], 0, 0, "intrinsics " + text}, false};
}

std::vector<std::filesystem::path> list_pngs(const std::filesystem::path& dir) {
  if (!std::filesystem::is_directory(dir)) throw std::runtime_error("--input '" + dir.string() + "': not a directory");
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (e.is_regular_file() && ext == ".png") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end(),
            [](const auto& a, const auto& b) { return a.filename().string() < b.filename().string(); });
  if (files.empty()) throw std::runtime_error("--input '" + dir.string() + "': no .png files");
  return files;
}

void read_depth(const std::filesystem::path& p, const std::string& format, liex::DepthImage& out) {
  if (format == "depth16")
    liex::read_depth_png16(p, out);
  else if (format == "nyu")
    liex::read_depth_png_nyu(p, out);
  else
    liex::read_depth_png(p, out);
}

template <class M, class L1, class L2>
int estimate_all(const Args& a, const M& model, const Camera& camera, const std::vector<std::filesystem::path>& files) {
  auto estimator = liex::load_estimator<M, L1, L2>(a.model, model);
  auto options = estimator.options();
  options.threads = a.threads;
  if (a.select == "metric") options.selection = liex::CandidateSelection::learned_metric;
  if (a.select == "average") options.selection = liex::CandidateSelection::average;
  if (a.select == "consensus") {
    options.selection = liex::CandidateSelection::metric_consensus;
    options.consensus_fraction = a.consensus;
    options.consensus_radius = a.consensus_radius;
  }
  estimator.set_options(options);
  const int joints = model.num_joints();
  const int frames = static_cast<int>(files.size());
  liex::PoseSequence seq = liex::PoseSequence::zeros(frames, joints);
  std::string csv = "frame,file,predicted_error_mm,status\n";
  liex::DepthImage depth;
  liex::EstimatorWorkspace<M> ws;
  int found = 0;
  double sum_predicted = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int f = 0; f < frames; ++f) {
    const auto& path = files[static_cast<std::size_t>(f)];
    read_depth(path, a.format, depth);
    liex::PinholeCamera<double> cam = camera.intrinsics;
    if (camera.preset && (depth.width() != cam.width || depth.height() != cam.height))
      throw std::runtime_error("'" + path.string() + "' is " + std::to_string(depth.width()) + "×" +
                               std::to_string(depth.height()) + " but camera preset '" + cam.name + "' is " +
                               std::to_string(cam.width) + "×" + std::to_string(cam.height) +
                               " (give fx,fy,cx,cy for other image sizes)");
    cam.width = depth.width();
    cam.height = depth.height();
    liex::Rng rng = liex::make_stream(a.seed, static_cast<std::uint64_t>(f));
    std::string status = "ok";
    char err[32] = "nan";
    try {
      const auto r = estimator.estimate(depth, cam, rng, ws);
      for (int j = 0; j < joints; ++j) seq.frame(f).col(j) = r.positions[static_cast<std::size_t>(j)].template cast<double>();
      std::snprintf(err, sizeof err, "%.3f", static_cast<double>(r.predicted_error_mm));
      ++found;
      sum_predicted += static_cast<double>(r.predicted_error_mm);
    } catch (const liex::NoForegroundError&) {
      seq.frame(f).setConstant(std::numeric_limits<double>::quiet_NaN());
      status = "no_object";
    }
    csv += std::to_string(f) + "," + path.filename().string() + "," + err + "," + status + "\n";
    if (!a.quiet)
      std::fprintf(stderr, "[liex-estimate] frame %d/%d %s: %s, predicted error %s mm\n", f + 1, frames,
                   path.filename().string().c_str(), status.c_str(), err);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  liex::write_pose_sequence(a.output, seq,
                            "liex-estimate: model " + a.model + ", input " + a.input + ", camera " +
                                camera.intrinsics.name + ", seed " + std::to_string(a.seed) +
                                "; one line per PNG in name order, nan = no object");
  if (!a.csv.empty()) {
    std::ofstream out(a.csv);
    if (!out) throw std::runtime_error("--csv '" + a.csv + "': cannot open for writing");
    out << csv;
    if (!out) throw std::runtime_error("--csv '" + a.csv + "': write failed");
  }
  std::printf("frames %d: %d estimated, %d no_object\n", frames, found, frames - found);
  if (found > 0) std::printf("mean predicted error %.3f mm\n", sum_predicted / found);
  std::printf("%.1f frames/s (%d thread%s)\n", frames / std::max(seconds, 1e-9), a.threads, a.threads == 1 ? "" : "s");
  return 0;
}

template <class M>
int with_skeleton(const Args& a, const liex::ModelFileInfo& info, const Camera& camera,
                  const std::vector<std::filesystem::path>& files) {
  const M model(static_cast<typename M::Scalar>(info.skeleton_scale));
  if (info.metric_learner != "forest-regressor")
    throw std::runtime_error("model file '" + a.model + "': liex-estimate reads metrics of 'forest-regressor', not '" +
                             info.metric_learner + "'");
  if (info.cascade_learner == "forest-regressor") return estimate_all<M, Forest, Forest>(a, model, camera, files);
  if (info.cascade_learner == "fern-regressor") return estimate_all<M, Ferns, Forest>(a, model, camera, files);
  throw std::runtime_error("model file '" + a.model + "': unsupported cascade learner '" + info.cascade_learner + "'");
}

int run(const Args& a) {
  if (a.threads < 1 || a.threads > 256) throw std::invalid_argument("--threads must be in 1..256");
  if (a.format != "auto" && a.format != "depth16" && a.format != "nyu")
    throw std::invalid_argument("--format must be auto, depth16 or nyu (got '" + a.format + "')");
  const Camera camera = parse_camera(a.camera);
  const auto info = liex::inspect_model_file(a.model);
  if (info.kind != liex::kEstimatorModelKind)
    throw std::runtime_error("model file '" + a.model + "': holds a '" + info.kind +
                             "' model, liex-estimate needs an 'estimator'");
  const auto files = list_pngs(a.input);
  if (!a.quiet)
    std::fprintf(stderr, "[liex-estimate] %s estimator (skeleton %s, cascade %s), %zu PNGs in %s\n",
                 info.skeleton_name.c_str(), info.skeleton.c_str(), info.cascade_learner.c_str(), files.size(),
                 a.input.c_str());
  if (info.skeleton_name == "mouse") return with_skeleton<liex::MouseSkeleton>(a, info, camera, files);
  if (info.skeleton_name == "fish") return with_skeleton<liex::FishSkeleton>(a, info, camera, files);
  if (info.skeleton_name == "hand") return with_skeleton<liex::HandSkeleton>(a, info, camera, files);
  throw std::runtime_error("model file '" + a.model + "': skeleton '" + info.skeleton +
                           "' is none of liex-estimate's (fish, mouse, hand)");
}

/// A command-line check for a number in (0, most] (NaN fails; most = +∞: any positive number).
CLI::Validator above_zero(double most) {
  char upper[32];
  std::snprintf(upper, sizeof upper, "%g", most);
  const std::string range = std::isinf(most) ? "> 0" : "in (0, " + std::string(upper) + "]";
  return CLI::Validator(
      [most, range](std::string& v) {
        double x = 0;
        return CLI::detail::lexical_cast(v, x) && x > 0 && x <= most ? std::string() : "'" + v + "' is not " + range;
      },
      range);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"liex-estimate: skeletal poses for a directory of depth PNGs with a saved Lie-X estimator"};
  Args a;
  app.add_option("--model", a.model, "estimator model file")->required();
  app.add_option("--input", a.input, "directory of depth PNGs (16-bit mm or NYU packed), estimated in name order")
      ->required();
  app.add_option("--camera", a.camera,
                 "camera preset (nyu-kinect, lie-x-mouse-primesense, lie-x-fish-raytrix) or fx,fy,cx,cy")
      ->required();
  app.add_option("--output", a.output, "pose-sequence file of the estimated joints (mm, camera frame)")->required();
  app.add_option("--csv", a.csv, "CSV: frame,file,predicted_error_mm,status");
  app.add_option("--format", a.format, "depth PNG layout: auto (from the header), depth16 or nyu");
  app.add_option("--threads", a.threads, "threads for the candidates of a frame (results do not depend on it)");
  app.add_option("--seed", a.seed, "seed of the initial poses");
  app.add_option("--select", a.select,
                 "candidate selection: metric (the paper's), average, or consensus (mean of the candidates "
                 "the metric ranks best); default: the model's")
      ->check(CLI::IsMember({"metric", "average", "consensus"}));
  app.add_option("--consensus", a.consensus, "--select consensus: share of the K_t candidates averaged")
      ->check(above_zero(1.0));
  app.add_option("--consensus-radius", a.consensus_radius,
                 "--select consensus: two shortlisted candidates are neighbours within this many skeleton sizes "
                 "(radius of gyration); the heaviest neighbourhood by 1 / predicted error is averaged (inf: no vote)")
      ->check(above_zero(std::numeric_limits<double>::infinity()));
  app.add_flag("--quiet", a.quiet, "no progress on stderr");
  CLI11_PARSE(app, argc, argv);
  return liex_cli::guarded_main("liex-estimate", [&] { return run(a); });
}
