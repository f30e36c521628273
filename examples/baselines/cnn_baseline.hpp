// The paper's CNN baseline (docs/cnn-baseline.md): a convolutional network that regresses the 3D
// joint positions from a cropped, 0–255-rescaled depth image of the object.
//
// This header is plain C++ (std + Eigen + liex): the network itself lives behind a pimpl in
// cnn_baseline.cpp, the only translation unit of liex that includes LibTorch, so whatever uses the
// baseline compiles without torch headers. The header also holds the torch-free mapping between a
// liex object view and the network's input and output:
//
//   input   the bounding box of the object's pixels (valid depth in the object-only view), grown to a
//           square around its centre so the shape is not distorted; object depths rescaled within the
//           crop to 32 (farthest) … 255 (nearest), everything else 0; resampled to input × input
//           (bilinear, averaged over ⌈side/input⌉² points per output pixel when shrinking). The
//           network sees this one channel replicated to three, as the paper's AlexNet did.
//   target  the joint positions p_j (camera frame, mm) relative to the reference c, the 3D centroid
//           of the object's back-projected pixels, divided by a scale s:
//               t_j = (p_j − c) / s,        p_j = c + s·t_j   (the inverse mapping),
//           with s the width in mm the square crop spans at the centroid's depth (side_px · c_z / f_x),
//           or a fixed scale when CnnInputOptions::fixed_scale_mm > 0. c and s come from the image
//           alone, so the inverse needs no ground truth. The crop-relative scale keeps the targets in
//           the units the network can see: after resizing, the image no longer shows the object's
//           size in mm, but it does show where a joint lies within the crop.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include <liex/estimation/cascade.hpp>
#include <liex/estimation/pose_features.hpp>

namespace liex_cnn {

/// Network size and training schedule.
struct CnnOptions {
  int input = 64;                ///< input side (px); ≥ 32
  int width = 16;                ///< channels of conv1; conv2..5 have 3, 6, 4, 4 times as many (AlexNet's ratios)
  int fc = 512;                  ///< units of each of the two hidden fully connected layers
  double dropout = 0.5;          ///< before each hidden fully connected layer, as in AlexNet
  int epochs = 30;
  int batch = 32;
  double learning_rate = 1e-3;   ///< Adam's initial step; cosine-annealed to 0 over the epochs
  double weight_decay = 1e-4;    ///< L2 penalty (Adam's weight_decay)
  int threads = 0;               ///< intra-op threads for training (0 = hardware concurrency)
  std::uint64_t seed = 1;        ///< weights, batch order and dropout
  bool quiet = true;             ///< no per-epoch progress on stderr
  std::string name = "cnn";
};

/// One training image: input × input values in 0–255 (row-major, one channel; replicated to three
/// inside the network) and its regression targets.
struct CnnSample {
  std::vector<float> image;
  std::vector<float> target;
};

struct CnnTrainingReport {
  std::vector<double> train_loss;       ///< per epoch: mean MSE over the epoch's batches (training mode)
  std::vector<double> validation_loss;  ///< per epoch, evaluation mode (empty without validation samples)
  double seconds = 0;
  int epochs = 0;
  std::int64_t parameters = 0;
};

/// An AlexNet-like regressor (5 convolutions + 3 fully connected layers, scaled to the input size),
/// trained from scratch with Adam on the mean squared error.
class CnnRegressor {
 public:
  CnnRegressor();
  ~CnnRegressor();
  CnnRegressor(CnnRegressor&&) noexcept;
  CnnRegressor& operator=(CnnRegressor&&) noexcept;
  CnnRegressor(const CnnRegressor&) = delete;
  CnnRegressor& operator=(const CnnRegressor&) = delete;

  /// Trains a new network on `samples` (all of the same sizes). `validation` samples only give the
  /// per-epoch validation loss; nothing is chosen by them.
  CnnTrainingReport train(const std::vector<CnnSample>& samples, const CnnOptions& options,
                          const std::vector<CnnSample>& validation = {});

  /// Network output for one input × input image (0–255).
  std::vector<float> predict(const std::vector<float>& image) const;
  /// Mean squared error over `samples` (evaluation mode).
  double loss(const std::vector<CnnSample>& samples) const;

  /// Intra-op threads for prediction (libtorch's setting is process-wide).
  static void set_threads(int threads);

  bool trained() const;
  int input() const;
  int outputs() const;
  std::int64_t parameters() const;

  /// The network (architecture and weights) in LibTorch's archive format.
  void save(const std::filesystem::path& path) const;
  static CnnRegressor load(const std::filesystem::path& path);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// ---------------------------------------------------------------------------------------------
// Object view ↔ network input and output (no torch).

struct CnnInputOptions {
  int input = 64;               ///< output image side (px)
  double fixed_scale_mm = 0.0;  ///< > 0: targets in units of this many mm instead of the crop's width
};

/// What the mapping needs from one view, computed from the image alone.
struct CnnFrame {
  std::vector<float> image;                         ///< input × input, 0–255
  Eigen::Vector3d reference = Eigen::Vector3d::Zero();  ///< centroid of the back-projected object pixels (mm)
  double scale_mm = 1.0;                            ///< target unit (mm)
  int pixels = 0;                                   ///< object pixels in the view
};

/// Crops, rescales and resizes the object of `view`; throws std::invalid_argument when the view has
/// no object pixel or the options are out of range.
inline CnnFrame make_cnn_frame(const liex::DepthView& view, const CnnInputOptions& o) {
  if (view.depth == nullptr) throw std::invalid_argument("cnn input: the object view has no depth image");
  if (o.input < 1) throw std::invalid_argument("cnn input: input size must be ≥ 1 (got " + std::to_string(o.input) + ")");
  if (!(o.fixed_scale_mm >= 0.0) || !std::isfinite(o.fixed_scale_mm))
    throw std::invalid_argument("cnn input: fixed scale must be a finite number ≥ 0");
  const liex::DepthImage& d = *view.depth;
  const auto& cam = view.camera;
  int u0 = d.width(), v0 = d.height(), u1 = -1, v1 = -1;
  float dmin = std::numeric_limits<float>::infinity(), dmax = -dmin;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  CnnFrame f;
  for (int v = 0; v < d.height(); ++v)
    for (int u = 0; u < d.width(); ++u) {
      const float z = d(u, v);
      if (!liex::DepthImage::valid(z)) continue;
      u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
      dmin = std::min(dmin, z), dmax = std::max(dmax, z);
      sum += cam.unproject(static_cast<float>(u) + 0.5f, static_cast<float>(v) + 0.5f, z).cast<double>();
      ++f.pixels;
    }
  if (f.pixels == 0) throw std::invalid_argument("cnn input: the object view has no valid depth pixel");
  f.reference = sum / f.pixels;
  // Square crop around the box centre (pixel edges: [u0, u1 + 1) × [v0, v1 + 1)).
  const double side = std::max(u1 + 1 - u0, v1 + 1 - v0);
  const double cu = 0.5 * (u0 + u1 + 1), cv = 0.5 * (v0 + v1 + 1);
  const double left = cu - side / 2, top = cv - side / 2;
  f.scale_mm = o.fixed_scale_mm > 0 ? o.fixed_scale_mm : side * f.reference.z() / static_cast<double>(cam.fx);
  if (!(f.scale_mm > 0) || !std::isfinite(f.scale_mm)) throw std::invalid_argument("cnn input: degenerate crop scale");
  const float range = dmax - dmin;
  const auto level = [&](int u, int v) -> double {  // 0–255 value of a source pixel (0 off the object)
    if (!d.contains(u, v)) return 0.0;
    const float z = d(u, v);
    if (!liex::DepthImage::valid(z)) return 0.0;
    return range > 0 ? 32.0 + 223.0 * static_cast<double>((dmax - z) / range) : 255.0;
  };
  const auto bilinear = [&](double x, double y) {  // x, y in pixel units; pixel centres at +0.5
    const double fx = x - 0.5, fy = y - 0.5;
    const int ix = static_cast<int>(std::floor(fx)), iy = static_cast<int>(std::floor(fy));
    const double ax = fx - ix, ay = fy - iy;
    return (1 - ay) * ((1 - ax) * level(ix, iy) + ax * level(ix + 1, iy)) +
           ay * ((1 - ax) * level(ix, iy + 1) + ax * level(ix + 1, iy + 1));
  };
  const int n = o.input;
  const double step = side / n;
  const int k = std::clamp(static_cast<int>(std::ceil(step - 1e-9)), 1, 8);
  f.image.assign(static_cast<std::size_t>(n) * static_cast<std::size_t>(n), 0.0f);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      double acc = 0;
      for (int a = 0; a < k; ++a)
        for (int b = 0; b < k; ++b)
          acc += bilinear(left + (c + (b + 0.5) / k) * step, top + (r + (a + 0.5) / k) * step);
      f.image[static_cast<std::size_t>(r) * static_cast<std::size_t>(n) + static_cast<std::size_t>(c)] =
          static_cast<float>(acc / (k * k));
    }
  return f;
}

/// Targets of joint positions (camera frame, mm): 3 values per joint, joint-major.
template <class Vector3>
std::vector<float> joints_to_target(const std::vector<Vector3>& joints, const CnnFrame& f) {
  std::vector<float> t;
  t.reserve(3 * joints.size());
  for (const auto& p : joints)
    for (int k = 0; k < 3; ++k) t.push_back(static_cast<float>((static_cast<double>(p[k]) - f.reference[k]) / f.scale_mm));
  return t;
}

/// The inverse: network output → joint positions (camera frame, mm) into `out` (num_joints entries).
template <class JointPositions>
void target_to_joints(const std::vector<float>& t, const CnnFrame& f, JointPositions& out) {
  if (t.size() != 3 * out.size())
    throw std::invalid_argument("cnn output: " + std::to_string(t.size()) + " values for " + std::to_string(out.size()) +
                                " joints (expected 3 per joint)");
  using Scalar = std::decay_t<decltype(out[0][0])>;
  for (std::size_t j = 0; j < out.size(); ++j)
    for (int k = 0; k < 3; ++k)
      out[j][k] = static_cast<Scalar>(f.reference[k] + f.scale_mm * static_cast<double>(t[3 * j + static_cast<std::size_t>(k)]));
}

/// The true joint positions of a training example (camera frame, mm).
template <liex::KinematicModel M>
std::vector<Eigen::Vector3d> true_joints(const M& model, const liex::TrainingExample<M>& ex) {
  std::vector<Eigen::Vector3d> p(static_cast<std::size_t>(model.num_joints()));
  for (int j = 0; j < model.num_joints(); ++j)
    p[static_cast<std::size_t>(j)] = ex.truth[static_cast<std::size_t>(j)].translation().template cast<double>();
  return p;
}

/// A training example as a CNN sample (image and targets of its true joints).
template <liex::KinematicModel M>
CnnSample make_cnn_sample(const M& model, const liex::TrainingExample<M>& ex, const CnnInputOptions& o) {
  CnnFrame f = make_cnn_frame(ex.view, o);
  CnnSample s;
  s.target = joints_to_target(true_joints(model, ex), f);
  s.image = std::move(f.image);
  return s;
}

}  // namespace liex_cnn
