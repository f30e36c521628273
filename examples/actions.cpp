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
// --repeats N: R_a from seeds S … S+N−1 as well (--fish-synthetic: the data too), the accuracy's
// spread over them, and for --fish-synthetic the Lie − joints gap's (JSON "repeats").
//
// Layout: actions/settings.hpp (options and shared helpers), actions/fish_synthetic.hpp (the
// --fish-synthetic mode); this file: --convert, the manifest experiment and the command line.
#include "actions/fish_synthetic.hpp"
#include "actions/settings.hpp"

namespace {

using namespace liex_actions;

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
  std::vector<FeaturePart> parts;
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
  for (const FeaturePart& part : parts) {
    const liex::ActionFeatureSet tr = train_all.rows(part.begin, part.dims), te = test_all.rows(part.begin, part.dims);
    const liex::ActionEvaluation ev = evaluate_part(st, part, tr, te, dataset, model.skeleton_name());
    nlohmann::ordered_json j = evaluation_json(ev, part.kind, part.dims);
    if (st.repeats > 1) {
      // The same split with R_a trained from further seeds: the spread of the accuracy over forests.
      std::vector<double> acc{ev.metrics.accuracy};
      std::vector<std::uint64_t> seeds{st.forest.seed};
      for (int r = 1; r < st.repeats; ++r) {
        liex::ActionClassifierParams p = st.forest;
        p.seed = st.forest.seed + static_cast<std::uint64_t>(r);
        acc.push_back(liex::train_and_evaluate(tr, te, p, part.tag()).metrics.accuracy);
        seeds.push_back(p.seed);
      }
      const AccuracySpread sp = accuracy_spread(acc);
      std::printf("over %d seeds: accuracy mean %.2f%%, std %.2f%%, min %.2f%%, max %.2f%%\n", st.repeats, 100.0 * sp.mean,
                  100.0 * sp.std, 100.0 * sp.min, 100.0 * sp.max);
      j["repeats"] = {{"seeds", seeds}};
      j["repeats"].update(spread_json(sp, acc));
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
  doc["forest"] = forest_json(st);
  if (parts.size() > 1) doc["by_features"] = by;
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
  app.add_option("--repeats", st.repeats, "also train R_a with the next seeds and report the accuracy's spread "
                 "(--fish-synthetic: the data from those seeds too, and the Lie - joints gap's spread)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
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
