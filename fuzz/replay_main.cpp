// liex-fuzz-replay: runs the model-loader fuzz entry point (load_model_fuzz.cpp) without libFuzzer,
// on a corpus generated here, so that any compiler (GCC + ASan/UBSan in CI) checks the loaders.
//
//   liex-fuzz-replay                      generated corpus + systematic mutations (the ctest)
//   liex-fuzz-replay FILE|DIR...          also replays these inputs (libFuzzer crash files, corpora)
//   liex-fuzz-replay --write-seeds DIR    writes the valid seed files and bare payloads to DIR (the
//                                         starting corpus of liex-fuzz-load-model) and exits
//
// The corpus: one valid file of every kind for the mouse (estimators with forest and fern cascades,
// forest and fern cascades, a metric, forest and fern learner files) built from small synthetic
// learners; every seed must decode (else the corpus would test nothing). Mutations: every truncation
// length of the two smallest files, every single-byte flip (xor 0xff and xor 0x01) of every header,
// the 32-bit values INT32_MAX, INT32_MIN, -1 and +inf (as float) written at every offset of the
// payloads of the three smallest files (re-checksummed), inputs that once crashed, and, with a fixed
// seed, 1500 random 1–4-byte flips of whole files and 1500 of bare payloads (fed past the checksum).
// Deterministic; prints the number of inputs.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <liex/estimation/serialize.hpp>
#include <liex/learn/serialize.hpp>
#include <liex/skeletons/mouse.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
extern std::size_t liex_fuzz_accepted;

namespace {

using Model = liex::MouseSkeleton;
using Forest = liex::learn::RandomForestRegressor<liex::PoseIndexedFeature>;
using Ferns = liex::learn::RandomFernRegressor<liex::PoseIndexedFeature>;
using Bytes = std::vector<std::uint8_t>;

liex::PoseIndexedFeature random_feature(liex::Rng& rng, int anchors) {
  liex::OffsetSampling s;
  s.anchors = anchors;
  return liex::sample_pose_feature(s, rng);
}

/// A forest of `trees` complete trees of depth 2 (splits 0, 1, 2 with children 1|2, 3|4, 5|6; leaves
/// 3..6) with `dim` outputs.
Forest synthetic_forest(int dim, int trees, int anchors, liex::Rng& rng) {
  std::vector<liex::learn::TreeNode<liex::PoseIndexedFeature>> nodes;
  std::vector<std::int32_t> roots;
  std::vector<float> leaves;
  for (int t = 0; t < trees; ++t) {
    const auto base = static_cast<std::int32_t>(nodes.size());
    const auto leaf0 = static_cast<std::int32_t>(leaves.size() / static_cast<std::size_t>(dim));
    roots.push_back(base);
    for (int k = 0; k < 3; ++k) {
      liex::learn::TreeNode<liex::PoseIndexedFeature> n;
      n.feature = random_feature(rng, anchors);
      n.threshold = liex::uniform<float>(rng, -30.0f, 30.0f);
      n.child = base + 1 + 2 * k;
      nodes.push_back(n);
    }
    for (int k = 0; k < 4; ++k) {
      liex::learn::TreeNode<liex::PoseIndexedFeature> n;
      n.child = -(leaf0 + k + 1);
      nodes.push_back(n);
      for (int d = 0; d < dim; ++d) leaves.push_back(liex::uniform<float>(rng, -0.05f, 0.05f));
    }
  }
  return Forest(liex::learn::FlatForest<liex::PoseIndexedFeature>::from_arrays(dim, std::move(nodes), std::move(roots),
                                                                                std::move(leaves)));
}

Ferns synthetic_ferns(int dim, int ferns, int depth, int anchors, liex::Rng& rng) {
  std::vector<liex::PoseIndexedFeature> features;
  std::vector<float> thresholds;
  for (int t = 0; t < ferns * depth; ++t) {
    features.push_back(random_feature(rng, anchors));
    thresholds.push_back(liex::uniform<float>(rng, -30.0f, 30.0f));
  }
  std::vector<float> leaves((static_cast<std::size_t>(ferns) << depth) * static_cast<std::size_t>(dim));
  for (auto& v : leaves) v = liex::uniform<float>(rng, -0.05f, 0.05f);
  return Ferns::from_arrays(dim, ferns, depth, std::move(features), std::move(thresholds), std::move(leaves));
}

template <class Learner>
Learner synthetic_learner(int dim, int anchors, liex::Rng& rng) {
  if constexpr (std::is_same_v<Learner, Forest>) {
    return synthetic_forest(dim, 2, anchors, rng);
  } else {
    return synthetic_ferns(dim, 2, 2, anchors, rng);
  }
}

template <class Learner>
liex::Cascade<Model, Learner> synthetic_cascade(const Model& m, int rounds, liex::Rng& rng) {
  std::vector<typename liex::Cascade<Model, Learner>::Stage> stages;
  for (int j = 0; j < m.num_joints(); ++j)
    if (m.dof(j).count() > 0)
      for (int c = 1; c <= rounds; ++c) stages.push_back({j, c, synthetic_learner<Learner>(m.dof(j).count(), 1, rng)});
  return liex::Cascade<Model, Learner>(rounds, std::move(stages));
}

struct Seed {
  std::string name;
  Bytes file;
  std::string kind;
  std::string skeleton;
};

Bytes payload_of(const Bytes& file) { return liex::decode_model(file, "seed").payload; }

std::vector<Seed> make_seeds() {
  const Model m;
  liex::Rng rng(20261214);
  const std::string id = liex::skeleton_identity(m);
  std::vector<Seed> seeds;
  const auto metric = liex::LearnedMetric<Model, Forest>(synthetic_forest(1, 2, m.num_joints(), rng));
  liex::EstimatorOptions eo;
  eo.candidates = 3;
  eo.threads = 1;
  {
    liex::PoseEstimator<Model, Forest, Forest> e(m, synthetic_cascade<Forest>(m, 2, rng), metric, eo);
    seeds.push_back({"estimator-forest", liex::encode_estimator(e), "estimator", id});
  }
  {
    auto o = eo;
    o.view.foreground.roi = liex::PixelBox{0, 0, 40, 40};
    o.selection = liex::CandidateSelection::average;
    liex::PoseEstimator<Model, Ferns, Forest> e(m, synthetic_cascade<Ferns>(m, 1, rng), metric, o);
    seeds.push_back({"estimator-ferns", liex::encode_estimator(e), "estimator", id});
  }
  seeds.push_back({"cascade-forest", liex::encode_cascade(m, synthetic_cascade<Forest>(m, 1, rng)), "cascade", id});
  seeds.push_back({"cascade-ferns", liex::encode_cascade(m, synthetic_cascade<Ferns>(m, 2, rng)), "cascade", id});
  seeds.push_back({"metric", liex::encode_metric(m, metric), "metric", id});
  {
    liex::ByteWriter w;
    liex::learn::write_learner(w, synthetic_forest(3, 1, 1, rng));
    seeds.push_back({"forest", liex::encode_model({liex::kModelFormatVersion, "forest-regressor", "", w.take()}),
                     "forest-regressor", ""});
  }
  {
    liex::ByteWriter w;
    liex::learn::write_learner(w, synthetic_ferns(2, 1, 3, 1, rng));
    seeds.push_back({"ferns", liex::encode_model({liex::kModelFormatVersion, "fern-regressor", "", w.take()}),
                     "fern-regressor", ""});
  }
  return seeds;
}

/// Every seed must load with its own type: otherwise the mutations would start from junk.
void check_seeds_decode(const std::vector<Seed>& seeds) {
  const Model m;
  for (const auto& s : seeds) {
    const std::string src = "seed '" + s.name + "'";
    if (s.name == "estimator-forest") (void)liex::decode_estimator<Model, Forest, Forest>(s.file, src, m);
    if (s.name == "estimator-ferns") (void)liex::decode_estimator<Model, Ferns, Forest>(s.file, src, m);
    if (s.name == "cascade-forest") (void)liex::decode_cascade<Model, Forest>(s.file, src, m);
    if (s.name == "cascade-ferns") (void)liex::decode_cascade<Model, Ferns>(s.file, src, m);
    if (s.name == "metric") (void)liex::decode_metric<Model, Forest>(s.file, src, m);
    if (s.name == "forest" || s.name == "ferns") (void)liex::decode_model(s.file, src, s.kind);
  }
}

/// Inputs that once crashed: a forest whose split node has child index INT32_MAX (the index check
/// computed child + 1 in 32 bits; fixed in learn/tree.hpp), as a learner file, a bare payload and in
/// a cascade stage.
std::vector<Bytes> regression_inputs() {
  const Model m;
  liex::ByteWriter forest;
  forest.put<std::int32_t>(2);  // leaf size
  forest.put<std::uint64_t>(2);
  const auto node = [&](std::int32_t child) {
    liex::PoseIndexedFeature f;
    for (int k = 0; k < 3; ++k) f.u[k] = f.v[k] = 1.0f;
    liex::write_feature(forest, f);
    forest.put<float>(0.5f);
    forest.put<std::int32_t>(child);
  };
  node(0x7fffffff);
  node(-1);
  forest.put_vector(std::vector<std::int32_t>{0});
  forest.put_vector(std::vector<float>{0.0f, 0.0f});
  liex::ByteWriter cascade;
  cascade.put_string("forest-regressor");
  cascade.put<std::int32_t>(1);
  cascade.put<std::uint64_t>(1);
  cascade.put<std::int32_t>(1);
  cascade.put<std::int32_t>(1);
  cascade.put_bytes(forest.bytes());
  return {liex::encode_model({liex::kModelFormatVersion, "forest-regressor", "", forest.bytes()}), forest.bytes(),
          liex::encode_model({liex::kModelFormatVersion, "cascade", liex::skeleton_identity(m), cascade.bytes()}),
          cascade.bytes()};
}

std::size_t header_size(const Seed& s) { return 8 + 4 + 8 + s.kind.size() + 8 + s.skeleton.size() + 8 + 8; }

std::size_t g_inputs = 0;
void feed(const Bytes& b) {
  ++g_inputs;
  LLVMFuzzerTestOneInput(b.data(), b.size());
}

Bytes read_file(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  if (!f) throw std::runtime_error("cannot read '" + p.string() + "'");
  return {std::istreambuf_iterator<char>(f), {}};
}

void write_file(const std::filesystem::path& p, const Bytes& b) {
  std::ofstream f(p, std::ios::binary);
  f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  if (!f) throw std::runtime_error("cannot write '" + p.string() + "'");
}

void random_flips(const Bytes& original, int count, liex::Rng& rng) {
  if (original.empty()) return;
  for (int i = 0; i < count; ++i) {
    Bytes b = original;
    const int flips = 1 + static_cast<int>(liex::uniform_index(rng, 4));
    for (int k = 0; k < flips; ++k) {
      const auto pos = static_cast<std::size_t>(liex::uniform_index(rng, b.size()));
      b[pos] = static_cast<std::uint8_t>(b[pos] ^ (1u + liex::uniform_index(rng, 255)));
    }
    feed(b);
  }
}

int run(int argc, char** argv) {
  const auto seeds = make_seeds();
  check_seeds_decode(seeds);
  if (argc == 3 && std::string(argv[1]) == "--write-seeds") {
    const std::filesystem::path dir = argv[2];
    std::filesystem::create_directories(dir);
    for (const auto& s : seeds) {
      write_file(dir / (s.name + ".liex"), s.file);
      write_file(dir / (s.name + ".payload"), payload_of(s.file));
    }
    std::printf("wrote %zu seed files and %zu payloads to %s\n", seeds.size(), seeds.size(), dir.string().c_str());
    return 0;
  }
  for (int i = 1; i < argc; ++i) {
    const std::filesystem::path p = argv[i];
    if (std::filesystem::is_directory(p)) {
      std::vector<std::filesystem::path> files;
      for (const auto& e : std::filesystem::directory_iterator(p))
        if (e.is_regular_file()) files.push_back(e.path());
      std::sort(files.begin(), files.end());
      for (const auto& f : files) feed(read_file(f));
    } else {
      feed(read_file(p));
    }
  }
  for (const auto& s : seeds) {
    feed(s.file);
    feed(payload_of(s.file));
  }
  // Every truncation of the two smallest files.
  std::vector<const Seed*> by_size;
  for (const auto& s : seeds) by_size.push_back(&s);
  std::sort(by_size.begin(), by_size.end(), [](const Seed* a, const Seed* b) { return a->file.size() < b->file.size(); });
  for (int k = 0; k < 2; ++k)
    for (std::size_t n = 0; n < by_size[static_cast<std::size_t>(k)]->file.size(); ++n)
      feed(Bytes(by_size[static_cast<std::size_t>(k)]->file.begin(),
                 by_size[static_cast<std::size_t>(k)]->file.begin() + static_cast<std::ptrdiff_t>(n)));
  // Every single-byte flip of every header.
  for (const auto& s : seeds)
    for (std::size_t i = 0; i < header_size(s); ++i)
      for (std::uint8_t x : {std::uint8_t{0xff}, std::uint8_t{0x01}}) {
        Bytes b = s.file;
        b[i] = static_cast<std::uint8_t>(b[i] ^ x);
        feed(b);
      }
  // Boundary values written over every offset of the payloads of the three smallest files, the
  // container re-checksummed (this is how the forest child-index overflow below was found).
  for (int k = 0; k < 3; ++k) {
    const Seed& s = *by_size[static_cast<std::size_t>(k)];
    const Bytes payload = payload_of(s.file);
    for (std::size_t i = 0; i + 4 <= payload.size(); ++i)
      for (std::uint32_t v : {0x7fffffffu, 0x80000000u, 0xffffffffu, 0x7f800000u}) {
        Bytes b = payload;
        for (int q = 0; q < 4; ++q) b[i + static_cast<std::size_t>(q)] = static_cast<std::uint8_t>(v >> (8 * q));
        feed(liex::encode_model({liex::kModelFormatVersion, s.kind, s.skeleton, b}));
      }
  }
  for (const auto& b : regression_inputs()) feed(b);
  // Random flips of whole files and of bare payloads.
  liex::Rng rng(7);
  for (const auto& s : seeds) {
    random_flips(s.file, 1500 / static_cast<int>(seeds.size()), rng);
    random_flips(payload_of(s.file), 1500 / static_cast<int>(seeds.size()), rng);
  }
  std::printf("fuzz replay: %zu inputs through LLVMFuzzerTestOneInput (%zu seeds), %zu decoded and exercised, no crash\n",
              g_inputs, seeds.size(), liex_fuzz_accepted);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "liex-fuzz-replay: error: %s\n", e.what());
    return 1;
  }
}
