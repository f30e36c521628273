// From a depth frame to the object-only view the features read: foreground extraction, then a crop
// of the object's bounding box (plus a margin) in which non-object pixels are invalid, with the
// camera's principal point shifted to the crop.
#pragma once

#include <cstddef>
#include <cstdint>

#include "liex/estimation/pose_features.hpp"
#include "liex/image/preprocess.hpp"

namespace liex {

struct ObjectViewOptions {
  ForegroundOptions foreground;
  int margin_px = 4;
};

/// Reusable buffers of make_object_view (no allocation per frame once sized).
struct ObjectViewWorkspace {
  Foreground foreground;
  DepthImage crop;
};

/// Extracts the object of `depth` and fills `ws.crop`; returns the view (pointing into ws) and the
/// start point (camera frame, mm). Throws NoForegroundError when the frame has no object.
template <class S>
DepthView make_object_view(const DepthImage& depth, const PinholeCamera<S>& camera, const ObjectViewOptions& o,
                           ObjectViewWorkspace& ws, Eigen::Vector3d& start) {
  extract_foreground(depth, camera, o.foreground, ws.foreground);
  const Foreground& fg = ws.foreground;
  const PixelBox box = PixelBox{fg.box.u0 - o.margin_px, fg.box.v0 - o.margin_px, fg.box.u1 + o.margin_px,
                                fg.box.v1 + o.margin_px}.clipped(depth.width(), depth.height());
  ws.crop.resize(box.width(), box.height());
  // The box is clipped to the image, so rows are copied through pointers (mask 1 = object), without
  // a per-pixel bounds check or branch.
  const auto frame_w = static_cast<std::size_t>(depth.width());
  for (int v = box.v0; v < box.v1; ++v) {
    const std::size_t row = static_cast<std::size_t>(v) * frame_w + static_cast<std::size_t>(box.u0);
    const float* d = depth.data() + row;
    const std::uint8_t* m = fg.mask.data() + row;
    float* c = ws.crop.data() + static_cast<std::size_t>(v - box.v0) * static_cast<std::size_t>(box.width());
    for (int u = 0; u < box.width(); ++u) c[u] = m[u] ? d[u] : DepthImage::kInvalid;
  }
  DepthView view;
  view.depth = &ws.crop;
  view.camera = camera.template cast<float>();
  view.camera.cx -= static_cast<float>(box.u0);
  view.camera.cy -= static_cast<float>(box.v0);
  view.camera.width = box.width();
  view.camera.height = box.height();
  PixelBox frame{0, 0, depth.width(), depth.height()};
  if (o.foreground.roi) frame = o.foreground.roi->clipped(depth.width(), depth.height());
  view.clipped = fg.box.u0 <= frame.u0 || fg.box.v0 <= frame.v0 || fg.box.u1 >= frame.u1 || fg.box.v1 >= frame.v1;
  start = fg.base_start;
  return view;
}

}  // namespace liex
