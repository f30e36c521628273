// The CNN baseline's network and training (docs/cnn-baseline.md): the only translation unit of liex
// that includes LibTorch.
//
// Network (AlexNet's layout, scaled to the input size N; widths w·{1, 3, 6, 4, 4}, AlexNet has
// 64·{1, 3, 6, 4, 4} in its common single-tower form):
//   conv1  k×k, stride s (N ≥ 192: 11×11 / 4 as AlexNet; N ≥ 112: 7×7 / 2; else 5×5 / 2), BN, ReLU, max-pool 3/2
//   conv2  5×5, BN, ReLU, max-pool 3/2
//   conv3  3×3, BN, ReLU;  conv4 3×3, BN, ReLU;  conv5 3×3, BN, ReLU, max-pool 3/2
//   fc6    dropout, linear → fc, ReLU;  fc7 dropout, linear → fc, ReLU;  fc8 linear → 3·joints
// Batch normalisation takes the place of AlexNet's local response normalisation: it is what makes
// training from scratch on a few hundred images stable (no ImageNet weights exist here).
#include "baselines/cnn_baseline.hpp"

#include <chrono>
#include <cstdio>
#include <numbers>
#include <thread>

#include <torch/torch.h>

namespace liex_cnn {
namespace {

namespace nn = torch::nn;

struct NetConfig {
  int input = 64, width = 16, fc = 512, outputs = 0;
  double dropout = 0.5;
};

struct NetImpl : nn::Module {
  NetConfig config;
  nn::Sequential features{nullptr}, head{nullptr};

  explicit NetImpl(const NetConfig& c) : config(c) {
    if (c.input < 32) throw std::invalid_argument("cnn: input size must be ≥ 32 (got " + std::to_string(c.input) + ")");
    if (c.width < 1 || c.fc < 1 || c.outputs < 1) throw std::invalid_argument("cnn: width, fc and outputs must be ≥ 1");
    if (!(c.dropout >= 0 && c.dropout < 1)) throw std::invalid_argument("cnn: dropout must be in [0, 1)");
    const int k1 = c.input >= 192 ? 11 : c.input >= 112 ? 7 : 5, s1 = c.input >= 192 ? 4 : 2;
    const std::int64_t w = c.width, c1 = w, c2 = 3 * w, c3 = 6 * w, c4 = 4 * w, c5 = 4 * w;
    const auto conv = [](std::int64_t in, std::int64_t out, int k, int stride) {
      return nn::Conv2d(nn::Conv2dOptions(in, out, k).stride(stride).padding(k / 2).bias(false));
    };
    const auto pool = [] { return nn::MaxPool2d(nn::MaxPool2dOptions(3).stride(2)); };
    features = nn::Sequential(conv(3, c1, k1, s1), nn::BatchNorm2d(c1), nn::ReLU(), pool(),  //
                              conv(c1, c2, 5, 1), nn::BatchNorm2d(c2), nn::ReLU(), pool(),  //
                              conv(c2, c3, 3, 1), nn::BatchNorm2d(c3), nn::ReLU(),          //
                              conv(c3, c4, 3, 1), nn::BatchNorm2d(c4), nn::ReLU(),          //
                              conv(c4, c5, 3, 1), nn::BatchNorm2d(c5), nn::ReLU(), pool());
    register_module("features", features);
    std::int64_t flat = 0;
    {
      torch::NoGradGuard no_grad;
      features->eval();
      flat = features->forward(torch::zeros({1, 3, c.input, c.input})).numel();
      features->train();
    }
    head = nn::Sequential(nn::Flatten(), nn::Dropout(c.dropout), nn::Linear(flat, c.fc), nn::ReLU(),  //
                          nn::Dropout(c.dropout), nn::Linear(c.fc, c.fc), nn::ReLU(), nn::Linear(c.fc, c.outputs));
    register_module("head", head);
  }

  /// x: [B, 1, N, N] in 0–255 → [B, outputs]. The one channel is replicated to three (the paper's
  /// input), then centred to [−1, 1].
  torch::Tensor forward(const torch::Tensor& x) {
    return head->forward(features->forward((x.expand({-1, 3, -1, -1}) / 127.5 - 1.0).contiguous()));
  }
};
TORCH_MODULE(Net);

void check_samples(const std::vector<CnnSample>& s, std::size_t pixels, std::size_t outputs, const std::string& what) {
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i].image.size() != pixels)
      throw std::invalid_argument("cnn: " + what + " sample " + std::to_string(i) + " has " + std::to_string(s[i].image.size()) +
                                  " pixels, expected " + std::to_string(pixels));
    if (s[i].target.size() != outputs)
      throw std::invalid_argument("cnn: " + what + " sample " + std::to_string(i) + " has " + std::to_string(s[i].target.size()) +
                                  " targets, expected " + std::to_string(outputs));
  }
}

/// Images [n, 1, N, N] and targets [n, outputs] of a sample list.
std::pair<torch::Tensor, torch::Tensor> stack(const std::vector<CnnSample>& s, int input, std::size_t outputs) {
  const auto n = static_cast<std::int64_t>(s.size());
  torch::Tensor x = torch::empty({n, 1, input, input});
  torch::Tensor y = torch::empty({n, static_cast<std::int64_t>(outputs)});
  float* xp = x.data_ptr<float>();
  float* yp = y.data_ptr<float>();
  for (const auto& e : s) {
    xp = std::copy(e.image.begin(), e.image.end(), xp);
    yp = std::copy(e.target.begin(), e.target.end(), yp);
  }
  return {x, y};
}

int resolve_threads(int threads) {
  if (threads > 0) return threads;
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

}  // namespace

struct CnnRegressor::Impl {
  Net net{nullptr};
  NetConfig config;

  double mse(const torch::Tensor& x, const torch::Tensor& y) {
    torch::NoGradGuard no_grad;
    net->eval();
    double sum = 0;
    const std::int64_t n = x.size(0), chunk = 64;
    for (std::int64_t b = 0; b < n; b += chunk) {
      const std::int64_t e = std::min(n, b + chunk);
      sum += torch::mse_loss(net->forward(x.slice(0, b, e)), y.slice(0, b, e), torch::Reduction::Sum).item<double>();
    }
    return n > 0 ? sum / static_cast<double>(n * y.size(1)) : 0.0;
  }
};

CnnRegressor::CnnRegressor() : impl_(std::make_unique<Impl>()) {}
CnnRegressor::~CnnRegressor() = default;
CnnRegressor::CnnRegressor(CnnRegressor&&) noexcept = default;
CnnRegressor& CnnRegressor::operator=(CnnRegressor&&) noexcept = default;

CnnTrainingReport CnnRegressor::train(const std::vector<CnnSample>& samples, const CnnOptions& o,
                                      const std::vector<CnnSample>& validation) {
  if (samples.size() < 2) throw std::invalid_argument("cnn: " + o.name + ": need at least 2 training samples");
  if (o.epochs < 1 || o.batch < 2) throw std::invalid_argument("cnn: " + o.name + ": epochs must be ≥ 1 and batch ≥ 2");
  if (!(o.learning_rate > 0) || !(o.weight_decay >= 0))
    throw std::invalid_argument("cnn: " + o.name + ": learning rate must be > 0 and weight decay ≥ 0");
  const std::size_t pixels = static_cast<std::size_t>(o.input) * static_cast<std::size_t>(std::max(0, o.input));
  const std::size_t outputs = samples.front().target.size();
  if (outputs == 0) throw std::invalid_argument("cnn: " + o.name + ": samples have no targets");
  check_samples(samples, pixels, outputs, "training");
  check_samples(validation, pixels, outputs, "validation");

  const auto t0 = std::chrono::steady_clock::now();
  at::set_num_threads(resolve_threads(o.threads));
  torch::manual_seed(o.seed);
  impl_->config = {o.input, o.width, o.fc, static_cast<int>(outputs), o.dropout};
  impl_->net = Net(impl_->config);
  Net& net = impl_->net;
  const auto [x, y] = stack(samples, o.input, outputs);
  torch::Tensor vx, vy;
  if (!validation.empty()) std::tie(vx, vy) = stack(validation, o.input, outputs);

  torch::optim::Adam optimiser(net->parameters(), torch::optim::AdamOptions(o.learning_rate).weight_decay(o.weight_decay));
  CnnTrainingReport rep;
  rep.parameters = parameters();
  const std::int64_t n = x.size(0), batch = o.batch;
  for (int epoch = 0; epoch < o.epochs; ++epoch) {
    const double lr = o.learning_rate * 0.5 * (1.0 + std::cos(std::numbers::pi * epoch / o.epochs));
    for (auto& group : optimiser.param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
    net->train();
    const torch::Tensor order = torch::randperm(n, torch::TensorOptions().dtype(torch::kLong));
    double sum = 0;
    std::int64_t seen = 0;
    for (std::int64_t b = 0; b < n; b += batch) {
      const std::int64_t e = std::min(n, b + batch);
      if (e - b < 2) break;  // batch normalisation needs two samples
      const torch::Tensor idx = order.slice(0, b, e);
      optimiser.zero_grad();
      const torch::Tensor loss = torch::mse_loss(net->forward(x.index_select(0, idx)), y.index_select(0, idx));
      loss.backward();
      optimiser.step();
      sum += loss.item<double>() * static_cast<double>(e - b);
      seen += e - b;
    }
    rep.train_loss.push_back(sum / static_cast<double>(seen));
    if (vx.defined()) rep.validation_loss.push_back(impl_->mse(vx, vy));
    rep.epochs = epoch + 1;
    if (!o.quiet) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (vx.defined())
        std::fprintf(stderr, "[%s] epoch %d/%d: train loss %.5f, validation loss %.5f (%.1f s)\n", o.name.c_str(), epoch + 1,
                     o.epochs, rep.train_loss.back(), rep.validation_loss.back(), s);
      else
        std::fprintf(stderr, "[%s] epoch %d/%d: train loss %.5f (%.1f s)\n", o.name.c_str(), epoch + 1, o.epochs,
                     rep.train_loss.back(), s);
    }
  }
  net->eval();
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

std::vector<float> CnnRegressor::predict(const std::vector<float>& image) const {
  if (!trained()) throw std::logic_error("cnn: predict before train or load");
  const int n = impl_->config.input;
  if (image.size() != static_cast<std::size_t>(n) * static_cast<std::size_t>(n))
    throw std::invalid_argument("cnn: image of " + std::to_string(image.size()) + " pixels, expected " + std::to_string(n) + "×" +
                                std::to_string(n));
  torch::NoGradGuard no_grad;
  impl_->net->eval();
  const torch::Tensor x = torch::from_blob(const_cast<float*>(image.data()), {1, 1, n, n}, torch::kFloat32);
  const torch::Tensor out = impl_->net->forward(x).contiguous();
  const float* p = out.data_ptr<float>();
  return std::vector<float>(p, p + out.numel());
}

double CnnRegressor::loss(const std::vector<CnnSample>& samples) const {
  if (!trained()) throw std::logic_error("cnn: loss before train or load");
  const std::size_t outputs = static_cast<std::size_t>(impl_->config.outputs);
  check_samples(samples, static_cast<std::size_t>(impl_->config.input) * static_cast<std::size_t>(impl_->config.input), outputs,
                "evaluation");
  if (samples.empty()) return 0.0;
  const auto [x, y] = stack(samples, impl_->config.input, outputs);
  return impl_->mse(x, y);
}

void CnnRegressor::set_threads(int threads) { at::set_num_threads(resolve_threads(threads)); }

bool CnnRegressor::trained() const { return !impl_->net.is_empty(); }
int CnnRegressor::input() const { return impl_->config.input; }
int CnnRegressor::outputs() const { return impl_->config.outputs; }
std::int64_t CnnRegressor::parameters() const {
  std::int64_t count = 0;
  if (trained())
    for (const auto& p : impl_->net->parameters()) count += p.numel();
  return count;
}

void CnnRegressor::save(const std::filesystem::path& path) const {
  if (!trained()) throw std::logic_error("cnn: save before train or load");
  try {
    torch::serialize::OutputArchive archive;
    const NetConfig& c = impl_->config;
    archive.write("liex_cnn_config", torch::tensor({static_cast<std::int64_t>(c.input), static_cast<std::int64_t>(c.width),
                                                    static_cast<std::int64_t>(c.fc), static_cast<std::int64_t>(c.outputs)},
                                                   torch::kLong));
    archive.write("liex_cnn_dropout", torch::tensor({c.dropout}, torch::kDouble));
    impl_->net->save(archive);
    archive.save_to(path.string());
  } catch (const c10::Error& e) {
    throw std::runtime_error(path.string() + ": cannot write the CNN: " + e.what_without_backtrace());
  }
}

CnnRegressor CnnRegressor::load(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error(path.string() + ": no such CNN file");
  CnnRegressor r;
  try {
    torch::serialize::InputArchive archive;
    archive.load_from(path.string());
    torch::Tensor config, dropout;
    archive.read("liex_cnn_config", config);
    archive.read("liex_cnn_dropout", dropout);
    if (config.numel() != 4 || dropout.numel() != 1) throw std::runtime_error(path.string() + ": malformed CNN configuration");
    const auto c = config.to(torch::kLong);
    r.impl_->config = {static_cast<int>(c[0].item<std::int64_t>()), static_cast<int>(c[1].item<std::int64_t>()),
                       static_cast<int>(c[2].item<std::int64_t>()), static_cast<int>(c[3].item<std::int64_t>()),
                       dropout.item<double>()};
    r.impl_->net = Net(r.impl_->config);
    r.impl_->net->load(archive);
    r.impl_->net->eval();
  } catch (const c10::Error& e) {
    throw std::runtime_error(path.string() + ": not a liex CNN file: " + e.what_without_backtrace());
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(path.string() + ": " + e.what());
  }
  return r;
}

}  // namespace liex_cnn
