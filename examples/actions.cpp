// liex-actions: action recognition on any skeleton dataset (paper §Action Recognition): Lie-algebra
// and joint-position descriptors, the random-forest classifier R_a, a subject-disjoint split.
//
//   liex-actions --manifest DIR/manifest.csv --skeleton kinect_sdk20 --unit mm
//                --train-subjects 1,3,5,7,9 --features both --json out.json --out DIR/results
//   liex-actions --convert utkinect --data ../shared/data/utkinect --out build/actions/utkinect
//   liex-actions --convert florence3d --data ../shared/data/florence3d --out build/actions/florence3d
//   liex-actions --fish-synthetic --features both --continuous 3000 --json fish.json --out DIR
//   liex-actions --fish-synthetic --fish-noise pipeline --fish-model DIR/model.liexmodel --features both
//
// The manifest is a CSV `sequence,label,subject` (liex/action/manifest.hpp); each sequence is a pose
// sequence file (one frame per line, J joints × x y z, NaN = missing) in the skeleton file's joint
// order, or in the order of a named mapping (--mapping). Measured joints are fitted to the skeleton
// frame by frame, resampled to 32 frames, and described by the {4, 2, 1} temporal pyramid
// (docs/actions.md). --features both evaluates the Lie features, the joint features and their
// concatenation; the top level of --json is the concatenation, "by_features" holds each kind.
// --fish-synthetic generates the synthetic fish action set (docs/actions.md §10-12) instead of reading
// a manifest; its --json top level is the Lie result and "by_features" holds lie and joints.
// --fish-noise pipeline renders every frame and estimates (--fish-pipeline estimate) or tracks
// (track) it with a fish estimator (--fish-model, else trained here with the quick preset), so R_a
// sees estimated poses; the JSON's "pipeline" holds the pose error, frames, fps and held frames.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <liex/action.hpp>
#include <liex/action/continuous.hpp>
#include <liex/action/fish_actions.hpp>
#include <liex/action/fish_pipeline.hpp>
#include <liex/action/fish_recording.hpp>
#include <liex/io/pose_sequence.hpp>
#include <liex/kinematics.hpp>

#include "common/cli.hpp"
#include "common/species_pipeline.hpp"

namespace {

namespace fs = std::filesystem;
using Model = liex::RuntimeSkeleton<double>;

struct Settings {
  // Convert mode.
  std::string convert, data, labels_file = "actionLabel.txt";
  // Experiment mode.
  std::string manifest, skeleton, unit = "mm", train_subjects, features = "both", json_path, out_dir, mapping;
  std::string compact_groups, group_twist = "relative";
  int frames = 32, min_frames = 7, fit_iterations = 20, threads = 0, repeats = 1;
  bool per_frame_scale = false, quiet = false;
  // --fish-synthetic mode.
  bool fish_synthetic = false;
  std::string fish_noise = "tracker";
  std::string fish_model, fish_pipeline = "estimate";  // --fish-noise pipeline
  int fish_candidates = 0, fish_particles = 200;
  int fish_train = 426, fish_test = 173, fish_max_frames = 135, continuous = 0, window = 32, stride = 4;
  int min_bout = 5, stitch_gap = 4;
  float threshold = 0.4f;
  liex::ActionClassifierParams forest;
};

// The long recording's seed, derived from --seed (a different stream from the sequence set's).
std::uint64_t mix_recording_seed(std::uint64_t seed) { return liex::mix_seed(seed ^ 0x636f6e74ULL); }

void log(const Settings& st, const std::string& line) {
  if (!st.quiet) std::fprintf(stderr, "[liex-actions] %s\n", line.c_str());
}
// Warnings are printed even with --quiet.
void warn(const std::string& line) { std::fprintf(stderr, "[liex-actions] warning: %s\n", line.c_str()); }

fs::path resolve_skeleton(const std::string& s) {
  if (fs::exists(s)) return s;
  const fs::path shipped = fs::path(LIEX_DEFAULT_SKELETON_DIR) / (s + ".json");
  if (fs::exists(shipped)) return shipped;
  throw std::invalid_argument("--skeleton: no file '" + s + "' (nor a shipped skeleton " + shipped.string() + ")");
}

// "fish", or joint groups separated by ';', each a ','-list of 0-based joint indices or inclusive
// ranges "a-b" (e.g. "1-9;10-20", the fish's groups).
liex::CompactLieForm parse_groups(const std::string& text, const std::string& twist) {
  liex::CompactLieForm f;
  auto split = [](const std::string& s, char sep) {
    std::vector<std::string> parts;
    std::size_t b = 0;
    for (;;) {
      const std::size_t e = s.find(sep, b);
      parts.push_back(s.substr(b, e == std::string::npos ? std::string::npos : e - b));
      if (e == std::string::npos) return parts;
      b = e + 1;
    }
  };
  if (text == "fish") {
    f = liex::CompactLieForm::fish();
  } else {
    for (const std::string& group : split(text, ';')) {
      std::vector<int> joints;
      for (const std::string& item : split(group, ',')) {
        const auto ends = split(item, '-');
        if (ends.size() > 2) throw std::invalid_argument("--compact-groups: bad range '" + item + "' in '" + text + "'");
        const int a = liex_cli::parse_list<int>(ends.front(), "--compact-groups").front();
        const int b = liex_cli::parse_list<int>(ends.back(), "--compact-groups").front();
        for (int j = a; j <= b; ++j) joints.push_back(j);
      }
      f.groups.push_back(joints);
    }
  }
  if (twist == "temporal") f.twist = liex::GroupTwist::temporal;
  return f;
}

nlohmann::ordered_json evaluation_json(const liex::ActionEvaluation& ev, const std::string& kind, int dims) {
  nlohmann::ordered_json j;
  j["accuracy"] = ev.metrics.accuracy;
  j["n_train"] = ev.n_train;
  j["n_test"] = ev.n_test;
  j["features"] = kind;
  nlohmann::ordered_json pc = nlohmann::ordered_json::object();
  for (std::size_t c = 0; c < ev.metrics.classes.size(); ++c) {
    const auto& s = ev.metrics.per_class[c];
    pc[ev.metrics.classes[c]] = {{"precision", s.precision}, {"recall", s.recall}, {"f1", s.f1}, {"support", s.support}};
  }
  j["per_class"] = pc;
  j["mean_class_accuracy"] = ev.metrics.mean_class_accuracy;
  j["macro_f1"] = ev.metrics.macro_f1;
  j["dims"] = dims;
  j["classes"] = ev.metrics.classes;
  nlohmann::ordered_json conf = nlohmann::ordered_json::array();
  for (Eigen::Index r = 0; r < ev.metrics.confusion.rows(); ++r) {
    std::vector<int> row;
    for (Eigen::Index c = 0; c < ev.metrics.confusion.cols(); ++c) row.push_back(ev.metrics.confusion(r, c));
    conf.push_back(row);
  }
  j["confusion"] = conf;
  j["train_seconds"] = ev.train_seconds;
  return j;
}

void write_outputs(const Settings& st, const liex::ActionEvaluation& ev, const liex::ActionFeatureSet& test,
                   const std::string& kind, const std::string& dataset, const std::string& skeleton_name) {
  if (st.out_dir.empty()) return;
  const fs::path out(st.out_dir);
  fs::create_directories(out);
  {
    std::ofstream f(out / ("confusion_" + kind + ".txt"));
    f << liex::format_confusion_text(ev.metrics);
    if (!f) throw std::runtime_error((out / ("confusion_" + kind + ".txt")).string() + ": write failed");
  }
  liex::write_confusion_svg(out / ("confusion_" + kind + ".svg"), ev.metrics, dataset + " — " + kind + " features");
  std::ofstream p(out / ("predictions_" + kind + ".csv"));
  p << "sequence,subject,label,predicted,probability\n";
  for (int i = 0; i < test.size(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    p << test.ids[k] << ',' << test.subjects[k] << ',' << test.classes[static_cast<std::size_t>(test.labels[k])] << ','
      << test.classes[static_cast<std::size_t>(ev.predicted[k])] << ','
      << ev.probabilities[k][static_cast<std::size_t>(ev.predicted[k])] << '\n';
  }
  if (!p) throw std::runtime_error((out / ("predictions_" + kind + ".csv")).string() + ": write failed");
  ev.model.save(out / ("model_" + kind + ".liex"), skeleton_name);
}

int run_convert(const Settings& st) {
  if (st.data.empty() || st.out_dir.empty()) throw std::invalid_argument("--convert needs --data DIR and --out DIR");
  liex::DatasetConversion c;
  auto logger = [&](const std::string& line) {
    if (line.rfind("warning: ", 0) == 0) {
      warn(line.substr(9));
    } else {
      log(st, line);
    }
  };
  if (st.convert == "utkinect") {
    liex::UtkinectOptions o;
    o.log = logger;
    o.labels_file = st.labels_file;
    c = liex::convert_utkinect(st.data, st.out_dir, o);
  } else {
    liex::ConvertOptions o;
    o.log = logger;
    c = liex::convert_florence3d(st.data, st.out_dir, o);
  }
  std::printf("dataset      %s\nsequences    %zu\nframes       %d\nsubjects     %zu\nclasses      %zu\nwarnings     %zu\n"
              "manifest     %s\n",
              c.dataset.c_str(), c.entries.size(), c.frames, c.subjects.size(), c.classes.size(), c.warnings.size(),
              c.manifest.string().c_str());
  const std::string skel = c.dataset == "utkinect" ? "kinect_sdk20" : "florence3d15";
  std::printf("next: liex-actions --manifest %s --skeleton %s --unit mm --train-subjects 1,3,5,7,9 --features both\n",
              c.manifest.string().c_str(), skel.c_str());
  return 0;
}

int run_experiment(const Settings& st) {
  if (st.manifest.empty() || st.skeleton.empty() || st.train_subjects.empty())
    throw std::invalid_argument("an experiment needs --manifest, --skeleton and --train-subjects (or use --convert)");
  const Model model = liex::load_skeleton<double>(resolve_skeleton(st.skeleton));
  const std::vector<int> columns = st.mapping.empty() ? model.file_order() : model.mapping(st.mapping);
  const double to_mm = st.unit == "m" ? 1000.0 : 1.0;
  const auto entries = liex::read_action_manifest(st.manifest);
  if (entries.empty()) throw std::invalid_argument("manifest '" + st.manifest + "' lists no sequences");
  std::vector<liex::ActionSample> samples;
  for (const auto& e : entries) samples.push_back({e.sequence, e.label, e.subject});

  liex::ActionExtractionOptions<double> xo;
  xo.descriptor.frames = st.frames;
  xo.descriptor.min_frames = st.min_frames;
  if (!st.compact_groups.empty()) xo.descriptor.compact = parse_groups(st.compact_groups, st.group_twist);
  xo.fit.fit.max_iterations = st.fit_iterations;
  xo.fit.common_scale = !st.per_frame_scale;
  xo.threads = st.threads;
  const int total = static_cast<int>(entries.size());
  int next_report = 0;
  xo.progress = [&](int done, int n) {
    if (done >= next_report || done == n) {
      log(st, "descriptors " + std::to_string(done) + "/" + std::to_string(n));
      next_report = done + std::max(1, n / 10);
    }
  };
  const liex::ActionFeatureKind kind = liex::parse_action_feature_kind(st.features);
  auto source = [&](int i) {
    const auto& e = entries[static_cast<std::size_t>(i)];
    return liex::sequence_in_model_order(liex::read_pose_sequence(e.path), columns, model.num_joints(), to_mm);
  };
  log(st, std::to_string(total) + " sequences, skeleton '" + model.skeleton_name() + "' (" +
              std::to_string(model.num_joints()) + " joints)");
  std::vector<liex::SkippedSequence> skipped;
  std::vector<liex::TrackFitReport> reports;
  const auto t0 = std::chrono::steady_clock::now();
  const liex::ActionFeatureSet all = liex::extract_action_features(model, samples, source, kind, xo, &skipped, &reports);
  const double feature_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (const auto& s : skipped) warn("skipped '" + s.id + "': " + s.reason);
  double rms = 0.0;
  int fitted = 0;
  for (const auto& r : reports)
    if (r.used > 0) rms += r.mean_rms_mm, ++fitted;

  std::vector<std::string> train_subjects;
  {
    std::size_t s = 0;
    while (s <= st.train_subjects.size()) {
      const std::size_t e = std::min(st.train_subjects.find(',', s), st.train_subjects.size());
      const std::string item = st.train_subjects.substr(s, e - s);
      if (!item.empty()) train_subjects.push_back(item);
      s = e + 1;
    }
  }
  for (const auto& t : train_subjects) {
    bool found = false;
    for (const auto& e : entries) found = found || liex::same_subject(e.subject, t);
    if (!found) warn("training subject '" + t + "' does not occur in the manifest");
  }
  const auto [train_all, test_all] = liex::split_by_subject(all, train_subjects);
  if (train_all.size() == 0) throw std::invalid_argument("no sequence belongs to the training subjects " + st.train_subjects);
  if (test_all.size() == 0) throw std::invalid_argument("every sequence belongs to a training subject: no test set");

  const liex::ActionDescriptor<Model> desc(model, xo.descriptor);
  struct Part {
    std::string kind;
    int begin, dims;
  };
  std::vector<Part> parts;
  if (kind == liex::ActionFeatureKind::lie) parts.push_back({"lie", 0, desc.lie_dims()});
  if (kind == liex::ActionFeatureKind::joints) parts.push_back({"joints", 0, desc.joint_dims()});
  if (kind == liex::ActionFeatureKind::both) {
    parts.push_back({"lie", 0, desc.lie_dims()});
    parts.push_back({"joints", desc.lie_dims(), desc.joint_dims()});
    parts.push_back({"both", 0, desc.lie_dims() + desc.joint_dims()});
  }

  const std::string dataset = fs::path(st.manifest).parent_path().filename().string();
  std::printf("manifest            %s\n", st.manifest.c_str());
  std::printf("skeleton            %s (%d joints, %d DoF)\n", model.skeleton_name().c_str(), model.num_joints(),
              model.num_dofs());
  std::printf("sequences           %d used, %zu skipped (train %d, test %d)\n", all.size(), skipped.size(),
              train_all.size(), test_all.size());
  std::printf("classes             %zu\n", all.classes.size());
  std::printf("fit residual        %.2f mm RMS (mean over sequences)\n", fitted > 0 ? rms / fitted : 0.0);
  std::printf("descriptor time     %.2f s\n", feature_seconds);

  nlohmann::ordered_json doc, by = nlohmann::ordered_json::object();
  for (const Part& part : parts) {
    const liex::ActionFeatureSet tr = train_all.rows(part.begin, part.dims), te = test_all.rows(part.begin, part.dims);
    const std::string tag = part.kind + ":" + std::to_string(part.dims);
    const liex::ActionEvaluation ev = liex::train_and_evaluate(tr, te, st.forest, tag);
    std::printf("\n== %s features (%d dims): accuracy %.2f%% (%d / %d), mean class accuracy %.2f%%, R_a training %.2f s\n",
                part.kind.c_str(), part.dims, 100.0 * ev.metrics.accuracy, ev.metrics.correct, ev.metrics.total,
                100.0 * ev.metrics.mean_class_accuracy, ev.train_seconds);
    std::printf("%s", liex::format_confusion_text(ev.metrics).c_str());
    write_outputs(st, ev, te, part.kind, dataset, model.skeleton_name());
    nlohmann::ordered_json j = evaluation_json(ev, part.kind, part.dims);
    if (st.repeats > 1) {
      // The same split with R_a trained from further seeds: the spread of the accuracy over forests.
      std::vector<double> acc{ev.metrics.accuracy};
      std::vector<std::uint64_t> seeds{st.forest.seed};
      for (int r = 1; r < st.repeats; ++r) {
        liex::ActionClassifierParams p = st.forest;
        p.seed = st.forest.seed + static_cast<std::uint64_t>(r);
        acc.push_back(liex::train_and_evaluate(tr, te, p, tag).metrics.accuracy);
        seeds.push_back(p.seed);
      }
      double mean = 0.0, var = 0.0;
      for (double a : acc) mean += a / static_cast<double>(acc.size());
      for (double a : acc) var += (a - mean) * (a - mean) / static_cast<double>(acc.size());
      const auto [lo, hi] = std::minmax_element(acc.begin(), acc.end());
      std::printf("over %d seeds: accuracy mean %.2f%%, std %.2f%%, min %.2f%%, max %.2f%%\n", st.repeats, 100.0 * mean,
                  100.0 * std::sqrt(var), 100.0 * *lo, 100.0 * *hi);
      j["repeats"] = {{"seeds", seeds}, {"accuracy", acc}, {"mean", mean}, {"std", std::sqrt(var)}, {"min", *lo}, {"max", *hi}};
    }
    if (parts.size() > 1 && part.kind != "both") by[part.kind] = j;
    if (parts.size() == 1 || part.kind == "both") doc = j;
  }
  doc["n_skipped"] = skipped.size();
  nlohmann::ordered_json sk = nlohmann::ordered_json::array();
  for (const auto& s : skipped) sk.push_back({{"sequence", s.id}, {"reason", s.reason}});
  doc["skipped"] = sk;
  doc["manifest"] = st.manifest;
  doc["skeleton"] = model.skeleton_name();
  doc["train_subjects"] = train_subjects;
  doc["feature_seconds"] = feature_seconds;
  doc["fit_rms_mm"] = fitted > 0 ? rms / fitted : 0.0;
  doc["forest"] = {{"trees", st.forest.trees}, {"max_depth", st.forest.max_depth}, {"min_samples", st.forest.min_samples},
                   {"candidate_features", st.forest.candidate_features}, {"seed", st.forest.seed}};
  if (parts.size() > 1) doc["by_features"] = by;
  if (!st.json_path.empty()) liex_cli::write_json(st.json_path, doc);
  return 0;
}

// --fish-noise pipeline: the fish estimator (--fish-model FILE, else trained here with the fish
// quick preset exactly as `liex-fish --preset quick --seed S` does) and the hook that renders and
// estimates or tracks every frame (liex/action/fish_pipeline.hpp).
struct FishPipelineRun {
  liex::FishEstimateHook hook;
  std::shared_ptr<liex::FishPipelineLog> log = std::make_shared<liex::FishPipelineLog>();
  nlohmann::ordered_json info;
  std::vector<std::string> notes;  // printed with the results
};

FishPipelineRun make_fish_pipeline(const Settings& st, int sequences) {
  namespace lp = liex::pipeline;
  FishPipelineRun p;
  const liex::FishSkeleton model;
  const auto t0 = std::chrono::steady_clock::now();
  std::optional<liex::FishEstimator> estimator;
  if (!st.fish_model.empty()) {
    estimator.emplace(liex::load_fish_estimator(st.fish_model));
    p.info["model"] = st.fish_model;
    p.notes.push_back("model               " + st.fish_model);
  } else {
    log(st, "no --fish-model: training a fish estimator with the quick preset");
    lp::PipelineConfig c = lp::make_config(liex::render::Species::fish, lp::Preset::quick);
    c.training.threads = st.threads;
    c.training.seed = st.forest.seed;
    c.training.quiet = st.quiet;
    c.training.cascade.name = "fish cascade";
    liex_cli::SpeciesSettings ss;
    ss.seed = st.forest.seed;
    ss.threads = st.threads;
    ss.quiet = st.quiet;
    lp::PoseList train_poses, test_poses;
    std::string source;
    liex_cli::plan_poses(model, c, ss, train_poses, test_poses, source);
    lp::DatasetOptions d;
    d.seed = liex::mix_seed(ss.seed ^ 0xD47Aull);
    d.threads = st.threads;
    d.quiet = st.quiet;
    d.name = "fish train";
    const auto train = lp::render_dataset(model, liex::render::setups::fish(), train_poses, c.view, d);
    if (train.size() == 0) throw std::runtime_error("fish quick preset: no usable rendered training frames");
    estimator.emplace(lp::train_lie_x(model, train, c.training, c.estimator));
    double lo = 1e300, hi = 0;
    for (const auto& ex : train.examples) lo = std::min(lo, ex.truth_scale), hi = std::max(hi, ex.truth_scale);
    p.info["model"] = "fish quick preset, trained here (" + source + ")";
    p.info["training_frames"] = train.size();
    p.info["training_scale_range"] = {lo, hi};
    char line[200];
    std::snprintf(line, sizeof line, "model               fish quick preset trained here: %d frames (%s), fitted scales %.3f-%.3f",
                  train.size(), source.c_str(), lo, hi);
    p.notes.push_back(line);
  }
  p.info["model_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Scale check: candidates keep their initial scale (the cascade does not refine it).
  const auto& init = estimator->options().initial;
  const double lo = init.scale_min * model.scale(), hi = init.scale_max * model.scale();
  std::vector<int> outside;
  for (const auto& f : liex::fish_outside_scale_range(lo, hi)) {
    outside.push_back(f.id);
    warn("fish " + std::to_string(f.id) + " (scale " + std::to_string(f.scale) + ", " + (f.id <= 5 ? "train" : "test") +
         ") is outside the estimator's candidate scales [" + std::to_string(lo) + ", " + std::to_string(hi) +
         "]: its size can only be estimated at the nearest end of that range");
  }
  p.info["candidate_scale_range"] = {lo, hi};
  p.info["fish_outside_scale_range"] = outside;

  liex::FishPipelineOptions po;
  po.mode = liex::parse_fish_pipeline_mode(st.fish_pipeline);
  po.candidates = st.fish_candidates;
  po.tracker.particles = st.fish_particles;
  p.info["mode"] = st.fish_pipeline;
  p.info["K_t"] = st.fish_candidates > 0 ? st.fish_candidates : estimator->options().candidates;
  if (po.mode == liex::FishPipelineMode::track) p.info["particles"] = st.fish_particles;
  if (!st.quiet) {
    const int step = std::max(1, sequences / 20);
    po.progress = [sequences, step, start = std::chrono::steady_clock::now()](const liex::FishPipelineTotals& t) {
      if (t.sequences % step != 0 && t.sequences < sequences) return;
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::fprintf(stderr, "[liex-actions] pipeline: %d/%d sequences, %d frames (%.1f frames/s), %d held\n", t.sequences,
                   sequences, t.frames, s > 0 ? t.frames / s : 0.0, t.held());
    };
  }
  p.hook = liex::make_fish_pipeline_estimate(std::move(*estimator), po, p.log);
  return p;
}

// Prints and returns the pose error of the tracks the classifier sees (and the pipeline's counts).
nlohmann::ordered_json report_fish_tracks(const liex::FishActionSet& set, const FishPipelineRun* pipe, double seconds,
                                          int threads) {
  const liex::FishPipelineSummary sum = liex::summarise_fish_tracks(set, pipe ? pipe->log.get() : nullptr);
  nlohmann::ordered_json j;
  if (pipe) {
    const liex::FishPipelineTotals t = pipe->log->totals();
    for (const auto& n : pipe->notes) std::printf("%s\n", n.c_str());
    const double fps = seconds > 0 ? t.frames / seconds : 0.0;
    const double thread_fps = t.render_seconds + t.estimate_seconds > 0 ? t.frames / (t.render_seconds + t.estimate_seconds) : 0.0;
    std::printf("pipeline            %s, K_t %d: %d frames of %d sequences in %.1f s (%.1f frames/s, %d threads; per "
                "thread %.1f frames/s: render %.1f s, estimate %.1f s)\n",
                pipe->info["mode"].get<std::string>().c_str(), pipe->info["K_t"].get<int>(), t.frames, t.sequences, seconds,
                fps, threads, thread_fps, t.render_seconds, t.estimate_seconds);
    std::printf("held frames         %d (%d without the fish in view, %d non-finite estimates) in %d sequences%s\n",
                t.held(), t.not_visible, t.failed, t.sequences_with_held_frames,
                pipe->info["mode"] == "track" ? (", " + std::to_string(t.reinitialisations) + " re-initialisations").c_str() : "");
    j = pipe->info;
    j["frames"] = t.frames;
    j["sequences"] = t.sequences;
    j["seconds"] = seconds;
    j["fps"] = fps;
    j["fps_per_thread"] = thread_fps;
    j["render_thread_seconds"] = t.render_seconds;
    j["estimate_thread_seconds"] = t.estimate_seconds;
    j["held_frames"] = t.held();
    j["not_visible_frames"] = t.not_visible;
    j["failed_frames"] = t.failed;
    j["sequences_with_held_frames"] = t.sequences_with_held_frames;
    j["reinitialisations"] = t.reinitialisations;
    std::string held = "  held frames by class:";
    nlohmann::ordered_json jh = nlohmann::ordered_json::object();
    for (int a = 0; a < liex::fish_action_count; ++a) {
      const std::string name(liex::fish_action_name(static_cast<liex::FishAction>(a)));
      held += " " + name + " " + std::to_string(sum.held_by_class[static_cast<std::size_t>(a)]);
      jh[name] = sum.held_by_class[static_cast<std::size_t>(a)];
    }
    std::printf("%s\n", held.c_str());
    j["held_frames_by_class"] = jh;
    std::printf("pose error          %.3f mm over the %d frames with their own estimate (held frames left out)\n",
                sum.estimated.mean_mm(), sum.estimated.frames);
    j["pose_error_estimated_frames_mm"] = sum.estimated.mean_mm();
  }
  std::printf("pose error          %.3f mm mean joint error per frame vs the truth, all frames (train fish %.3f, test fish %.3f)\n",
              sum.all.mean_mm(), sum.train.mean_mm(), sum.test.mean_mm());
  std::string classes = "  by class:", fish = "  scale by fish (true → estimated mean [min, max]):";
  nlohmann::ordered_json jc = nlohmann::ordered_json::object(), jf = nlohmann::ordered_json::array();
  char buf[160];
  for (int a = 0; a < liex::fish_action_count; ++a) {
    const auto& e = sum.by_class[static_cast<std::size_t>(a)];
    if (e.frames == 0) continue;
    const std::string name(liex::fish_action_name(static_cast<liex::FishAction>(a)));
    std::snprintf(buf, sizeof buf, " %s %.2f", name.c_str(), e.mean_mm());
    classes += buf;
    jc[name] = e.mean_mm();
  }
  for (const auto& f : sum.by_fish) {
    std::snprintf(buf, sizeof buf, " %d: %.2f → %.3f [%.2f, %.2f]", f.fish, f.true_scale, f.mean_estimated, f.min_estimated,
                  f.max_estimated);
    fish += buf;
    jf.push_back({{"fish", f.fish}, {"true", f.true_scale}, {"mean", f.mean_estimated}, {"min", f.min_estimated},
                  {"max", f.max_estimated}});
  }
  std::printf("%s\n%s\n", classes.c_str(), fish.c_str());
  j["pose_error_mm"] = sum.all.mean_mm();
  j["pose_error_train_mm"] = sum.train.mean_mm();
  j["pose_error_test_mm"] = sum.test.mean_mm();
  j["pose_error_by_class_mm"] = jc;
  j["scale_by_fish"] = jf;
  return j;
}

// --fish-synthetic: the generated fish action set (liex/action/fish_actions.hpp), ground-truth poses
// plus tracker noise, fish 1-5 train / 6-7 test; optionally --continuous FRAMES: a long recording of
// a test fish labelled frame by frame with a sliding window (liex/action/continuous.hpp).
int run_fish_synthetic(const Settings& st) {
  using Fish = liex::FishSkeleton;
  const Fish fish;
  liex::FishActionOptions fo;
  fo.seed = st.forest.seed;
  fo.n_train = st.fish_train;
  fo.n_test = st.fish_test;
  fo.max_frames = st.fish_max_frames;
  fo.noisy = st.fish_noise == "tracker";
  fo.threads = st.threads;
  std::optional<FishPipelineRun> pipe;
  if (st.fish_noise == "pipeline") {
    pipe.emplace(make_fish_pipeline(st, fo.n_train + fo.n_test));
    fo.estimate = pipe->hook;
  } else if (!st.fish_model.empty()) {
    warn("--fish-model is used by --fish-noise pipeline only; ignored");
  }
  auto t0 = std::chrono::steady_clock::now();
  const liex::FishActionSet set = liex::generate_fish_actions(fo);
  const double gen_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  int shortest = 1 << 30, longest = 0;
  for (const auto& t : set.tracks) shortest = std::min(shortest, t.size()), longest = std::max(longest, t.size());
  log(st, "generated " + std::to_string(set.tracks.size()) + " fish action sequences");

  liex::ActionExtractionOptions<double> xo;
  xo.descriptor.frames = st.frames;
  xo.descriptor.min_frames = st.min_frames;
  xo.descriptor.compact = liex::CompactLieForm::fish();
  xo.threads = st.threads;
  xo.skip_unusable = false;
  const liex::ActionFeatureKind kind = liex::parse_action_feature_kind(st.features);
  t0 = std::chrono::steady_clock::now();
  const liex::ActionFeatureSet all = liex::extract_action_features(
      fish, set.samples, [&](int i) { return set.tracks[static_cast<std::size_t>(i)]; }, kind, xo);
  const double feature_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto [train_all, test_all] = liex::split_by_subject(all, set.train_subjects);

  const liex::ActionDescriptor<Fish> desc(fish, xo.descriptor);
  struct Part {
    std::string kind;
    int begin, dims;
  };
  std::vector<Part> parts;
  if (kind == liex::ActionFeatureKind::lie || kind == liex::ActionFeatureKind::both) parts.push_back({"lie", 0, desc.lie_dims()});
  if (kind == liex::ActionFeatureKind::joints) parts.push_back({"joints", 0, desc.joint_dims()});
  if (kind == liex::ActionFeatureKind::both) parts.push_back({"joints", desc.lie_dims(), desc.joint_dims()});

  std::printf("dataset             synthetic fish actions (seed %llu, %s)\n", static_cast<unsigned long long>(fo.seed),
              pipe ? "full pipeline: rendered, then estimated" : fo.noisy ? "ground truth + tracker noise" : "ground truth");
  std::printf("sequences           %d (train %d: fish 1-5, test %d: fish 6-7), %d-%d frames\n", all.size(),
              train_all.size(), test_all.size(), shortest, longest);
  std::printf("classes             %zu\n", all.classes.size());
  std::printf("generation time     %.2f s\ndescriptor time     %.2f s\n", gen_seconds, feature_seconds);
  std::printf("R_a                 %d trees, depth %d\n", st.forest.trees, st.forest.max_depth);
  const nlohmann::ordered_json tracks_json = report_fish_tracks(set, pipe ? &*pipe : nullptr, gen_seconds, st.threads);

  nlohmann::ordered_json doc, by = nlohmann::ordered_json::object();
  std::optional<liex::ActionClassifier> lie_model;
  for (const Part& part : parts) {
    const liex::ActionFeatureSet tr = train_all.rows(part.begin, part.dims), te = test_all.rows(part.begin, part.dims);
    const std::string tag = part.kind + ":" + std::to_string(part.dims);
    const liex::ActionEvaluation ev = liex::train_and_evaluate(tr, te, st.forest, tag);
    std::printf("\n== %s features (%d dims): accuracy %.2f%% (%d / %d), mean class accuracy %.2f%%, R_a training %.2f s\n",
                part.kind.c_str(), part.dims, 100.0 * ev.metrics.accuracy, ev.metrics.correct, ev.metrics.total,
                100.0 * ev.metrics.mean_class_accuracy, ev.train_seconds);
    std::printf("%s", liex::format_confusion_text(ev.metrics).c_str());
    write_outputs(st, ev, te, part.kind, "synthetic fish actions", "fish");
    nlohmann::ordered_json j = evaluation_json(ev, part.kind, part.dims);
    if (parts.size() == 1) doc = j;
    else by[part.kind] = j;
    if (part.kind == "lie") lie_model = ev.model;
  }
  if (parts.size() > 1) {  // top level: the paper's comparison, Lie features first
    doc = by["lie"];  // "features": "lie"; each kind in "by_features"
    doc["by_features"] = by;
    std::printf("\nLie minus joints: %+.2f points\n",
                100.0 * (by["lie"]["accuracy"].get<double>() - by["joints"]["accuracy"].get<double>()));
  }
  doc["dataset"] = "fish-synthetic";
  doc["seed"] = fo.seed;
  doc["noise"] = st.fish_noise;
  doc["train_subjects"] = set.train_subjects;
  doc["test_subjects"] = liex::fish_test_subjects();
  doc["frames_min"] = shortest;
  doc["frames_max"] = longest;
  doc["generation_seconds"] = gen_seconds;
  doc[pipe ? "pipeline" : "tracks"] = tracks_json;
  doc["feature_seconds"] = feature_seconds;
  doc["forest"] = {{"trees", st.forest.trees}, {"max_depth", st.forest.max_depth}, {"min_samples", st.forest.min_samples},
                   {"candidate_features", st.forest.candidate_features}, {"seed", st.forest.seed}};

  if (st.continuous > 0) {
    if (!lie_model) throw std::invalid_argument("--continuous needs the Lie features (--features lie or both)");
    liex::FishRecordingOptions ro;
    ro.frames = st.continuous;
    ro.seed = mix_recording_seed(fo.seed);
    ro.noisy = fo.noisy;
    liex::FishRecording rec = liex::generate_fish_recording(ro);
    liex::SlidingWindowOptions wo;
    wo.window = st.window;
    wo.stride = st.stride;
    wo.descriptor = xo.descriptor;
    wo.threads = st.threads;
    liex::BoutOptions bo;
    bo.threshold = st.threshold;
    bo.min_bout = st.min_bout;
    bo.stitch_gap = st.stitch_gap;

    // R_a for windows: trained on the windows of one recording per training fish (1-5), each as
    // long as the test recording, labelled by their centre frame.
    std::vector<liex::PoseTrack<Fish>> train_recs;
    std::vector<std::vector<int>> train_labels;
    std::vector<std::string> train_fish;
    for (int f = 1; f <= 5; ++f) {
      liex::FishRecordingOptions tro = ro;
      tro.fish = f;
      tro.seed = mix_recording_seed(fo.seed + static_cast<std::uint64_t>(f));
      liex::FishRecording r = liex::generate_fish_recording(tro);
      train_recs.push_back(std::move(r.track));
      train_labels.push_back(std::move(r.labels));
      train_fish.push_back(std::to_string(f));
    }
    if (pipe) {  // the recordings through the pipeline too (one sequence per recording, in parallel)
      std::vector<liex::PoseTrack<Fish>*> tracks{&rec.track};
      for (auto& t : train_recs) tracks.push_back(&t);
      auto seed_of = [&](std::size_t i) { return liex::mix_seed(ro.seed ^ static_cast<std::uint64_t>(i + 1)); };
      liex::ThreadPool pool(st.threads);
      pool.parallel_for(0, static_cast<std::ptrdiff_t>(tracks.size()), [&](std::ptrdiff_t i) {
        const auto k = static_cast<std::size_t>(i);
        *tracks[k] = pipe->hook(*tracks[k], seed_of(k));
      });
      // The recordings are not kept inside the field of view: say how much of each was held.
      nlohmann::ordered_json held = nlohmann::ordered_json::array();
      for (std::size_t i = 0; i < tracks.size(); ++i) {
        const auto r = pipe->log->find(seed_of(i));
        const int fish_id = i == 0 ? ro.fish : static_cast<int>(i);
        if (!r) continue;
        held.push_back({{"fish", fish_id}, {"frames", r->frames}, {"held", r->held()}});
        std::printf("pipeline recording  fish %d (%s): %d of %d frames held (fish out of view)\n", fish_id,
                    i == 0 ? "test" : "training", r->held(), r->frames);
        if (r->held() * 10 > r->frames)
          warn("the pipeline held " + std::to_string(r->held()) + " of " + std::to_string(r->frames) +
               " frames of the recording of fish " + std::to_string(fish_id) +
               ": the fish left the field of view; its labels are not meaningful");
      }
      pipe->info["recordings"] = held;
    }
    t0 = std::chrono::steady_clock::now();
    const liex::ActionFeatureSet windows =
        liex::window_training_set(fish, train_recs, train_labels, all.classes, train_fish, wo);
    const liex::ActionClassifier window_model =
        liex::ActionClassifier::train(windows.features, windows.labels, windows.classes, st.forest, "lie:window");
    const double window_train_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    nlohmann::ordered_json cj;
    cj["frames"] = st.continuous;
    cj["fish"] = ro.fish;
    cj["true_segments"] = rec.segments.size();
    cj["window"] = wo.window;
    cj["stride"] = wo.stride;
    cj["threshold"] = bo.threshold;
    cj["min_bout"] = bo.min_bout;
    cj["stitch_gap"] = bo.stitch_gap;
    cj["training_windows"] = windows.size();
    if (pipe) {
      cj["pipeline_pose_error_mm"] = liex::fish_track_error(rec.truth, rec.track).mean_mm();
      cj["pipeline_recordings"] = pipe->info["recordings"];
    }
    cj["window_training_seconds"] = window_train_seconds;
    auto evaluate = [&](const liex::ActionClassifier& model, const std::string& name, bool primary) {
      const auto t1 = std::chrono::steady_clock::now();
      const Eigen::MatrixXf p = liex::label_frames(fish, rec.track, model, wo);
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
      const std::vector<liex::Bout> bouts = liex::extract_bouts(p, bo);
      const std::vector<int> argmax = liex::threshold_labels(p, 0.0f);
      const std::vector<int> final_labels = liex::bouts_to_frame_labels(bouts, static_cast<int>(p.cols()));
      const liex::ActionMetrics raw = liex::frame_metrics(rec.labels, argmax, all.classes);
      const liex::ActionMetrics post = liex::frame_metrics(rec.labels, final_labels, all.classes);
      int unlabelled = 0;
      for (int l : final_labels) unlabelled += l < 0 ? 1 : 0;
      std::printf("\n== continuous labelling, R_a trained on %s: %d frames of fish %d (%zu actions), window %d, "
                  "stride %d, %.2f s\n", name.c_str(), st.continuous, ro.fish, rec.segments.size(), wo.window, wo.stride,
                  seconds);
      std::printf("frame accuracy      %.2f%% (argmax), %.2f%% after bouts (threshold %.2f, min bout %d, stitch gap %d; "
                  "%d frames unlabelled)\n", 100.0 * raw.accuracy, 100.0 * post.accuracy,
                  static_cast<double>(bo.threshold), bo.min_bout, bo.stitch_gap, unlabelled);
      std::printf("bouts               %zu found, %zu true\n", bouts.size(), rec.segments.size());
      std::printf("%s", liex::format_confusion_text(post).c_str());
      nlohmann::ordered_json j;
      j["frame_accuracy_argmax"] = raw.accuracy;
      j["frame_accuracy"] = post.accuracy;
      j["macro_f1"] = post.macro_f1;
      j["macro_f1_argmax"] = raw.macro_f1;
      j["unlabelled_frames"] = unlabelled;
      j["bouts"] = bouts.size();
      j["seconds"] = seconds;
      nlohmann::ordered_json pc = nlohmann::ordered_json::object();
      for (std::size_t c = 0; c < all.classes.size(); ++c)
        pc[all.classes[c]] = {{"precision", post.per_class[c].precision}, {"recall", post.per_class[c].recall},
                              {"f1", post.per_class[c].f1}, {"f1_argmax", raw.per_class[c].f1}};
      j["per_class"] = pc;
      if (primary && !st.out_dir.empty()) {
        fs::create_directories(st.out_dir);
        liex::write_bouts_csv(fs::path(st.out_dir) / "bouts.csv", bouts, all.classes);
        liex::write_frame_labels_csv(fs::path(st.out_dir) / "frame_labels.csv", final_labels, p, all.classes, &rec.labels);
      }
      return j;
    };
    cj["window_trained"] = evaluate(window_model, "recording windows of fish 1-5", true);
    cj["sequence_trained"] = evaluate(*lie_model, "the segmented training sequences", false);
    doc["continuous"] = cj;
  }
  if (!st.json_path.empty()) liex_cli::write_json(st.json_path, doc);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"liex-actions: action recognition with Lie-algebra and joint-position descriptors (Lie-X R_a) on a "
               "manifest of pose-sequence files, or --convert a public dataset into that format."};
  Settings st;
  app.add_option("--convert", st.convert, "convert a dataset (utkinect or florence3d) into manifest + sequences")
      ->check(CLI::IsMember({"utkinect", "florence3d"}));
  app.add_option("--data", st.data, "--convert: the dataset folder")->check(CLI::ExistingDirectory);
  app.add_option("--labels", st.labels_file, "--convert utkinect: the label file in --data")->capture_default_str();
  app.add_option("--manifest", st.manifest, "CSV with header sequence,label,subject")->check(CLI::ExistingFile);
  app.add_option("--skeleton", st.skeleton, "skeleton JSON file, or the name of a shipped one (e.g. kinect_sdk20)");
  app.add_option("--unit", st.unit, "units of the sequence files")->check(CLI::IsMember({"mm", "m"}))->capture_default_str();
  app.add_option("--train-subjects", st.train_subjects, "comma-separated training subjects; all others are tested");
  app.add_option("--features", st.features, "lie, joints, or both (each kind and their concatenation)")
      ->check(CLI::IsMember({"lie", "joints", "both"}))
      ->capture_default_str();
  app.add_option("--json", st.json_path, "write the results as JSON here");
  app.add_option("--out", st.out_dir, "output folder (confusion matrices, predictions, models; --convert: the dataset)");
  app.add_option("--mapping", st.mapping, "joint order of the sequence files: a mapping named in the skeleton file "
                                          "(default: the order the skeleton file lists its joints)");
  app.add_option("--compact-groups", st.compact_groups,
                 "compact Lie form: 'fish' or joint groups of 0-based skeleton indices, e.g. '1-9;10-20'");
  app.add_option("--group-twist", st.group_twist, "twist averaged over a compact group")
      ->check(CLI::IsMember({"relative", "temporal"}))
      ->capture_default_str();
  app.add_option("--frames", st.frames, "frames every sequence is resampled to")->capture_default_str();
  app.add_option("--min-frames", st.min_frames, "shorter sequences are skipped with a warning")->capture_default_str();
  app.add_option("--fit-iterations", st.fit_iterations, "Levenberg-Marquardt iterations per frame")->capture_default_str();
  app.add_flag("--per-frame-scale", st.per_frame_scale, "keep each frame's fitted scale (default: the sequence median)");
  app.add_option("--trees", st.forest.trees, "R_a trees")->capture_default_str();
  app.add_option("--depth", st.forest.max_depth, "R_a tree depth")->capture_default_str();
  app.add_option("--min-samples", st.forest.min_samples, "R_a: nodes with fewer sequences become leaves")->capture_default_str();
  app.add_option("--mtry", st.forest.candidate_features, "R_a: dimensions tried per split (0 = sqrt(D))")->capture_default_str();
  app.add_option("--seed", st.forest.seed, "R_a random seed (--fish-synthetic: also seeds the generated data)")->capture_default_str();
  app.add_option("--repeats", st.repeats, "also train R_a with the next seeds and report the accuracy's spread")
      ->capture_default_str();
  app.add_option("--threads", st.threads, "threads (0 = all)")->capture_default_str();
  app.add_flag("--quiet", st.quiet, "no progress on stderr");
  app.add_flag("--fish-synthetic", st.fish_synthetic,
               "generate the synthetic fish action set (9 classes, 7 fish; train fish 1-5, test 6-7) and evaluate R_a");
  app.add_option("--fish-noise", st.fish_noise, "--fish-synthetic: tracker noise on the ground truth, none, or pipeline "
                                                "(render every frame, estimate or track it with a fish estimator)")
      ->check(CLI::IsMember({"tracker", "none", "pipeline"}))
      ->capture_default_str();
  app.add_option("--fish-model", st.fish_model, "--fish-noise pipeline: a saved fish estimator (liex-fish --out DIR: "
                                                "DIR/model.liexmodel; default: train one here with the quick preset)");
  app.add_option("--fish-pipeline", st.fish_pipeline, "--fish-noise pipeline: per-frame estimation or the Lie-X tracker")
      ->check(CLI::IsMember({"estimate", "track"}))
      ->capture_default_str();
  app.add_option("--fish-candidates", st.fish_candidates, "--fish-noise pipeline: K_t (0 = the model's)")->capture_default_str();
  app.add_option("--fish-particles", st.fish_particles, "--fish-pipeline track: K_r")->capture_default_str();
  app.add_option("--fish-train", st.fish_train, "--fish-synthetic: training sequences")->capture_default_str();
  app.add_option("--fish-test", st.fish_test, "--fish-synthetic: test sequences")->capture_default_str();
  app.add_option("--fish-max-frames", st.fish_max_frames, "--fish-synthetic: longest sequence")->capture_default_str();
  app.add_option("--continuous", st.continuous,
                 "--fish-synthetic: also label a long recording of this many frames (test fish 6) frame by frame")
      ->capture_default_str();
  app.add_option("--window", st.window, "--continuous: sliding-window length (frames)")->capture_default_str();
  app.add_option("--stride", st.stride, "--continuous: frames between windows")->capture_default_str();
  app.add_option("--threshold", st.threshold, "--continuous: minimum probability of a labelled frame")->capture_default_str();
  app.add_option("--min-bout", st.min_bout, "--continuous: shorter bouts are dropped (frames)")->capture_default_str();
  app.add_option("--stitch-gap", st.stitch_gap, "--continuous: same-label bouts this close are merged (frames)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  st.forest.threads = st.threads;

  return liex_cli::guarded_main("liex-actions", [&] {
    if (st.fish_synthetic) return run_fish_synthetic(st);
    return st.convert.empty() ? run_experiment(st) : run_convert(st);
  });
}
