// liex-actions --fish-synthetic: the generated fish action set, optionally through the full
// pipeline (--fish-noise pipeline), and continuous labelling of a long recording.
#pragma once

#include "actions/settings.hpp"

namespace liex_actions {

// --fish-noise pipeline: the fish estimator (--fish-model FILE, else trained here with the fish
// quick preset exactly as `liex-fish --preset quick --seed S` does) and the hook that renders and
// estimates or tracks every frame (liex/action/fish_pipeline.hpp).
struct FishPipelineRun {
  liex::FishEstimateHook hook;
  std::shared_ptr<liex::FishPipelineLog> log = std::make_shared<liex::FishPipelineLog>();
  nlohmann::ordered_json info;
  std::vector<std::string> notes;  // printed with the results
};

inline FishPipelineRun make_fish_pipeline(const Settings& st, int sequences) {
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
  // Scale check: candidates keep their initial scale (the cascade does not refine it). With the
  // area scale the range moves with each frame's estimate, so no fish is outside it by its size.
  const auto& init = estimator->options().initial;
  const double lo = init.scale_min * model.scale(), hi = init.scale_max * model.scale();
  const bool from_area = init.area_scale > 0;
  p.info["initial_scale_from_area"] = from_area;
  std::vector<int> outside;
  for (const auto& f : from_area ? std::vector<liex::FishIndividual>{} : liex::fish_outside_scale_range(lo, hi)) {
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
    const int step = std::max(1, sequences / 20), sets = st.repeats;
    po.progress = [sequences, sets, step, start = std::chrono::steady_clock::now()](const liex::FishPipelineTotals& t) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double fps = s > 0 ? t.frames / s : 0.0;
      if (t.sequences <= sequences * sets) {  // the sets of sequences (one per --repeats seed) come first
        const int in_set = (t.sequences - 1) % sequences + 1, set = (t.sequences - 1) / sequences + 1;
        if (in_set % step != 0 && in_set < sequences) return;
        const std::string of_set = sets > 1 ? " (set " + std::to_string(set) + " of " + std::to_string(sets) + ")" : "";
        std::fprintf(stderr, "[liex-actions] pipeline: %d/%d sequences%s, %d frames (%.1f frames/s), %d held\n", in_set,
                     sequences, of_set.c_str(), t.frames, fps, t.held());
      } else {  // the long recordings of --continuous go through the same hook afterwards
        std::fprintf(stderr, "[liex-actions] pipeline: %d sequences and %d recordings, %d frames (%.1f frames/s), %d held\n",
                     sequences * sets, t.sequences - sequences * sets, t.frames, fps, t.held());
      }
    };
  }
  p.hook = liex::make_fish_pipeline_estimate(std::move(*estimator), po, p.log);
  return p;
}

// Prints and returns the pose error of the tracks the classifier sees (and the pipeline's counts).
inline nlohmann::ordered_json report_fish_tracks(const liex::FishActionSet& set, const FishPipelineRun* pipe, double seconds,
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
                fps, liex::ThreadPool::resolve(threads), thread_fps, t.render_seconds, t.estimate_seconds);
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

// One generated fish action set and its descriptors, split fish 1-5 train / 6-7 test.
struct FishFeatures {
  liex::FishActionSet set;
  liex::ActionFeatureSet all, train, test;
  double gen_seconds = 0, feature_seconds = 0;
  int shortest = 0, longest = 0;
};

inline FishFeatures make_fish_features(const liex::FishActionOptions& fo, liex::ActionFeatureKind kind,
                                       const liex::ActionExtractionOptions<double>& xo) {
  const liex::FishSkeleton fish;
  FishFeatures f;
  auto t0 = std::chrono::steady_clock::now();
  f.set = liex::generate_fish_actions(fo);
  f.gen_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  f.shortest = 1 << 30;
  for (const auto& t : f.set.tracks) f.shortest = std::min(f.shortest, t.size()), f.longest = std::max(f.longest, t.size());
  t0 = std::chrono::steady_clock::now();
  f.all = liex::extract_action_features(
      fish, f.set.samples, [&](int i) { return f.set.tracks[static_cast<std::size_t>(i)]; }, kind, xo);
  f.feature_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::tie(f.train, f.test) = liex::split_by_subject(f.all, f.set.train_subjects);
  return f;
}

// --repeats N with --fish-synthetic: the data and R_a from seeds S+1 … S+N−1 as well (each seed a new
// set of sequences, noise and forests; --fish-noise pipeline reuses the estimator), so the accuracy of
// each kind and the Lie − joints gap are reported with their spread over seeds, not from one draw.
inline nlohmann::ordered_json report_fish_repeats(const Settings& st, liex::FishActionOptions fo,
                                                  liex::ActionFeatureKind kind,
                                                  const liex::ActionExtractionOptions<double>& xo,
                                                  const std::vector<FeaturePart>& parts, const std::vector<double>& first) {
  std::vector<std::uint64_t> seeds{fo.seed};
  std::vector<std::vector<double>> acc(parts.size());  // [part][seed]
  for (std::size_t k = 0; k < parts.size(); ++k) acc[k].push_back(first[k]);
  const std::uint64_t base = fo.seed;
  for (int r = 1; r < st.repeats; ++r) {
    fo.seed = base + static_cast<std::uint64_t>(r);
    liex::ActionClassifierParams p = st.forest;
    p.seed = fo.seed;
    const FishFeatures f = make_fish_features(fo, kind, xo);
    std::string line = "seed " + std::to_string(fo.seed) + ":";
    for (std::size_t k = 0; k < parts.size(); ++k) {
      const FeaturePart& part = parts[k];
      const double a = liex::train_and_evaluate(f.train.rows(part.begin, part.dims), f.test.rows(part.begin, part.dims), p,
                                                part.tag()).metrics.accuracy;
      acc[k].push_back(a);
      char buf[64];
      std::snprintf(buf, sizeof buf, " %s %.2f%%", part.kind.c_str(), 100.0 * a);
      line += buf;
    }
    seeds.push_back(fo.seed);
    log(st, "repeat " + std::to_string(r + 1) + "/" + std::to_string(st.repeats) + ", " + line);
  }
  std::printf("\n== over %d seeds (%llu-%llu; data and R_a): per seed", st.repeats, static_cast<unsigned long long>(base),
              static_cast<unsigned long long>(seeds.back()));
  for (const auto& part : parts) std::printf(" %s", part.kind.c_str());
  std::printf(" (%%)\n");
  for (std::size_t s = 0; s < seeds.size(); ++s) {
    std::printf("  %llu", static_cast<unsigned long long>(seeds[s]));
    for (std::size_t k = 0; k < parts.size(); ++k) std::printf(" %.2f", 100.0 * acc[k][s]);
    std::printf("\n");
  }
  nlohmann::ordered_json j;
  j["seeds"] = seeds;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const AccuracySpread sp = accuracy_spread(acc[k]);
    std::printf("%-8s accuracy mean %.2f%% (std %.2f, 95%% interval of the mean ±%.2f), min %.2f%%, max %.2f%%\n",
                parts[k].kind.c_str(), 100.0 * sp.mean, 100.0 * sp.std, 100.0 * sp.ci95, 100.0 * sp.min, 100.0 * sp.max);
    j[parts[k].kind] = spread_json(sp, acc[k]);
  }
  if (parts.size() == 2 && parts[0].kind == "lie" && parts[1].kind == "joints") {  // the paper's comparison
    std::vector<double> gap;
    int both_met = 0;
    for (std::size_t s = 0; s < seeds.size(); ++s) {
      gap.push_back(acc[0][s] - acc[1][s]);
      both_met += acc[0][s] >= 0.90 && gap.back() >= 0.10 - 1e-12 ? 1 : 0;
    }
    const AccuracySpread sp = accuracy_spread(gap);
    std::printf("Lie - joints gap mean %+.2f points (std %.2f, 95%% interval of the mean ±%.2f), min %+.2f, max %+.2f; "
                "seeds with Lie >= 90%% and >= 10 points above joints (the paper: 91.33 vs 79.19): %d / %zu\n",
                100.0 * sp.mean, 100.0 * sp.std, 100.0 * sp.ci95, 100.0 * sp.min, 100.0 * sp.max, both_met, seeds.size());
    j["gap"] = spread_json(sp, gap, "difference");
    j["seeds_lie_90_and_gap_10"] = both_met;
  }
  return j;
}

// --fish-synthetic: the generated fish action set (liex/action/fish_actions.hpp), ground-truth poses
// plus tracker noise, fish 1-5 train / 6-7 test; optionally --continuous FRAMES: a long recording of
// a test fish labelled frame by frame with a sliding window (liex/action/continuous.hpp).
inline int run_fish_synthetic(const Settings& st) {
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
  liex::ActionExtractionOptions<double> xo;
  xo.descriptor.frames = st.frames;
  xo.descriptor.min_frames = st.min_frames;
  xo.descriptor.compact = liex::CompactLieForm::fish();
  xo.threads = st.threads;
  xo.skip_unusable = false;
  const liex::ActionFeatureKind kind = liex::parse_action_feature_kind(st.features);
  const FishFeatures ff = make_fish_features(fo, kind, xo);
  const liex::FishActionSet& set = ff.set;
  const liex::ActionFeatureSet &all = ff.all, &train_all = ff.train, &test_all = ff.test;
  const double gen_seconds = ff.gen_seconds, feature_seconds = ff.feature_seconds;
  const int shortest = ff.shortest, longest = ff.longest;
  log(st, "generated " + std::to_string(set.tracks.size()) + " fish action sequences");

  const liex::ActionDescriptor<Fish> desc(fish, xo.descriptor);
  std::vector<FeaturePart> parts;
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
  std::vector<double> first_accuracy;
  for (const FeaturePart& part : parts) {
    const liex::ActionEvaluation ev = evaluate_part(st, part, train_all.rows(part.begin, part.dims),
                                                    test_all.rows(part.begin, part.dims), "synthetic fish actions", "fish");
    nlohmann::ordered_json j = evaluation_json(ev, part.kind, part.dims);
    if (parts.size() == 1) doc = j;
    else by[part.kind] = j;
    if (part.kind == "lie") lie_model = ev.model;
    first_accuracy.push_back(ev.metrics.accuracy);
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
  doc["forest"] = forest_json(st);
  if (st.repeats > 1) doc["repeats"] = report_fish_repeats(st, fo, kind, xo, parts, first_accuracy);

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
      // Say how much of each recording was held (none since the recordings stay in the tank; a held
      // frame means the estimate failed or the fish was out of view).
      nlohmann::ordered_json held = nlohmann::ordered_json::array();
      for (std::size_t i = 0; i < tracks.size(); ++i) {
        const auto r = pipe->log->find(seed_of(i));
        const int fish_id = i == 0 ? ro.fish : static_cast<int>(i);
        if (!r) continue;
        held.push_back({{"fish", fish_id}, {"frames", r->frames}, {"held", r->held()}});
        std::printf("pipeline recording  fish %d (%s): %d of %d frames held (fish out of view or no estimate)\n", fish_id,
                    i == 0 ? "test" : "training", r->held(), r->frames);
        if (r->held() * 10 > r->frames)
          warn("the pipeline held " + std::to_string(r->held()) + " of " + std::to_string(r->frames) +
               " frames of the recording of fish " + std::to_string(fish_id) +
               " (out of view or no estimate); its labels are not meaningful");
      }
      pipe->info["recordings"] = held;
    }
    auto t0 = std::chrono::steady_clock::now();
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


}  // namespace liex_actions
