// liex-actions: action recognition on any skeleton dataset (paper §Action Recognition): Lie-algebra
// and joint-position descriptors, the random-forest classifier R_a, a subject-disjoint split.
//
//   liex-actions --manifest DIR/manifest.csv --skeleton kinect_sdk20 --unit mm
//                --train-subjects 1,3,5,7,9 --features both --json out.json --out DIR/results
//   liex-actions --convert utkinect --data ../shared/data/utkinect --out build/actions/utkinect
//   liex-actions --convert florence3d --data ../shared/data/florence3d --out build/actions/florence3d
//   liex-actions --fish-synthetic --features both --continuous 3000 --json fish.json --out DIR
//
// The manifest is a CSV `sequence,label,subject` (liex/action/manifest.hpp); each sequence is a pose
// sequence file (one frame per line, J joints × x y z, NaN = missing) in the skeleton file's joint
// order, or in the order of a named mapping (--mapping). Measured joints are fitted to the skeleton
// frame by frame, resampled to 32 frames, and described by the {4, 2, 1} temporal pyramid
// (docs/actions.md). --features both evaluates the Lie features, the joint features and their
// concatenation; the top level of --json is the concatenation, "by_features" holds each kind.
// --fish-synthetic generates the synthetic fish action set (docs/actions.md §10-12) instead of reading
// a manifest; its --json top level is the Lie result and "by_features" holds lie and joints.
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
#include <liex/action/fish_recording.hpp>
#include <liex/io/pose_sequence.hpp>
#include <liex/kinematics.hpp>

#include "common/cli.hpp"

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
  if (st.fish_noise == "pipeline")
    throw std::invalid_argument("--fish-noise pipeline (render every frame, estimate with a trained fish model) needs the "
                                "fish estimation pipeline, which is not available yet: plug it into "
                                "FishActionOptions::estimate (docs/actions.md §10)");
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
              fo.noisy ? "ground truth + tracker noise" : "ground truth");
  std::printf("sequences           %d (train %d: fish 1-5, test %d: fish 6-7), %d-%d frames\n", all.size(),
              train_all.size(), test_all.size(), shortest, longest);
  std::printf("classes             %zu\n", all.classes.size());
  std::printf("generation time     %.2f s\ndescriptor time     %.2f s\n", gen_seconds, feature_seconds);
  std::printf("R_a                 %d trees, depth %d\n", st.forest.trees, st.forest.max_depth);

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
  doc["feature_seconds"] = feature_seconds;
  doc["forest"] = {{"trees", st.forest.trees}, {"max_depth", st.forest.max_depth}, {"min_samples", st.forest.min_samples},
                   {"candidate_features", st.forest.candidate_features}, {"seed", st.forest.seed}};

  if (st.continuous > 0) {
    if (!lie_model) throw std::invalid_argument("--continuous needs the Lie features (--features lie or both)");
    liex::FishRecordingOptions ro;
    ro.frames = st.continuous;
    ro.seed = mix_recording_seed(fo.seed);
    ro.noisy = fo.noisy;
    const liex::FishRecording rec = liex::generate_fish_recording(ro);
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
                                                "(render + estimate; not available yet)")
      ->check(CLI::IsMember({"tracker", "none", "pipeline"}))
      ->capture_default_str();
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
