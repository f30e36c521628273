// Connected components of a binary pixel mask (row-major, non-zero = set) by run-length union-find:
// each row's runs of set pixels are joined with the overlapping runs of the row above (4- or
// 8-connected), components are the union-find roots, and the pixels are labelled run by run. It
// touches each set pixel a constant number of times and needs no recursion or pixel stack, which
// matters for noisy depth masks with thousands of speckle components (the per-pixel flood fill it
// replaced took 38 % of a mouse frame's estimation time on a mask holding the whole noisy floor).
// Buffers live in a workspace that callers
// keep across frames, so labelling allocates only when the image (or its run count) grows.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "liex/image/pixel_box.hpp"

namespace liex {

enum class Connectivity {
  four = 4,   ///< edge neighbours only
  eight = 8,  ///< edge and corner neighbours
};

/// A horizontal run of set pixels: [begin, end) of row `row`.
struct PixelRun {
  std::int32_t row = 0, begin = 0, end = 0;
  std::int32_t parent = 0;  ///< union-find parent (a run index); a root's is itself
};

struct ComponentWorkspace {
  std::vector<std::int32_t> labels;  ///< per pixel: 0 = not set, k ≥ 1 = component k
  std::vector<std::int32_t> sizes;   ///< sizes[k − 1] = pixel count of component k
  std::vector<PixelRun> runs;        ///< the mask's runs in raster order
  std::vector<std::int32_t> run_labels;  ///< per run: its component
};

namespace components_detail {
inline std::int32_t find_root(std::vector<PixelRun>& runs, std::int32_t i) {
  while (runs[std::size_t(i)].parent != i) {
    auto& r = runs[std::size_t(i)];
    r.parent = runs[std::size_t(r.parent)].parent;  // path halving
    i = r.parent;
  }
  return i;
}
/// Joins the components of runs a and b; the root is the lower run index (the earlier run in
/// raster order), so a component's root is its first run.
inline void join(std::vector<PixelRun>& runs, std::int32_t a, std::int32_t b) {
  a = find_root(runs, a);
  b = find_root(runs, b);
  if (a == b) return;
  if (a < b) runs[std::size_t(b)].parent = a;
  else runs[std::size_t(a)].parent = b;
}
}  // namespace components_detail

namespace components_detail {
/// The first u in [u, end) with row[u] set (end if none): eight pixels per step while all are
/// clear (masks are mostly long stretches of background).
inline int skip_clear(const std::uint8_t* row, int u, int end) {
  for (std::uint64_t word; u + 8 <= end; u += 8) {
    std::memcpy(&word, row + u, 8);
    if (word != 0) break;
  }
  while (u < end && !row[u]) ++u;
  return u;
}
/// The first u in [u, end) with row[u] clear (end if none): eight pixels per step while none is.
inline int skip_set(const std::uint8_t* row, int u, int end) {
  constexpr std::uint64_t ones = 0x0101010101010101ull, highs = 0x8080808080808080ull;
  for (std::uint64_t word; u + 8 <= end; u += 8) {
    std::memcpy(&word, row + u, 8);
    if ((word - ones) & ~word & highs) break;  // some byte is zero
  }
  while (u < end && row[u]) ++u;
  return u;
}

/// The runs of the set pixels inside `box` (clipped to the image), joined into components:
/// ws.runs, ws.run_labels and ws.sizes; returns the number of components, numbered in raster order
/// of their first (top-left-most) pixel.
inline int label_runs(std::span<const std::uint8_t> mask, int width, int height, Connectivity connectivity,
                      ComponentWorkspace& ws, PixelBox box) {
  const std::size_t n = std::size_t(width > 0 ? width : 0) * std::size_t(height > 0 ? height : 0);
  if (mask.size() != n)
    throw std::invalid_argument("label_components: mask has " + std::to_string(mask.size()) + " values for a " +
                                std::to_string(width) + "x" + std::to_string(height) + " image");
  if (n > std::size_t(INT32_MAX)) throw std::invalid_argument("label_components: image too large for 32-bit labels");
  box = box.clipped(width, height);
  ws.sizes.clear();
  ws.runs.clear();
  // 8-connectivity also joins runs that touch only diagonally.
  const std::int32_t d = connectivity == Connectivity::eight ? 1 : 0;
  std::size_t prev_first = 0, prev_last = 0;  // the previous row's runs: [prev_first, prev_last)
  for (int v = box.v0; v < box.v1; ++v) {
    const std::uint8_t* row = mask.data() + std::size_t(v) * std::size_t(width);
    const std::size_t first = ws.runs.size();
    std::size_t k = prev_first;  // the first run above that may still overlap
    int u = box.u0;
    while (u < box.u1) {
      u = skip_clear(row, u, box.u1);
      if (u == box.u1) break;
      const int b = u;
      u = skip_set(row, u, box.u1);
      const auto self = static_cast<std::int32_t>(ws.runs.size());
      ws.runs.push_back({v, b, u, self});
      // Runs above that end before this one starts (less the diagonal) overlap no later run either.
      while (k < prev_last && ws.runs[k].end + d <= b) ++k;
      for (std::size_t j = k; j < prev_last && ws.runs[j].begin < u + d; ++j) join(ws.runs, self, static_cast<std::int32_t>(j));
    }
    prev_first = first;
    prev_last = ws.runs.size();
  }
  ws.run_labels.resize(ws.runs.size());
  std::int32_t label = 0;
  for (std::size_t i = 0; i < ws.runs.size(); ++i) {
    const auto root = find_root(ws.runs, static_cast<std::int32_t>(i));
    // Roots are each component's first run, met before its other runs.
    if (root == static_cast<std::int32_t>(i)) {
      ws.run_labels[i] = ++label;
      ws.sizes.push_back(0);
    } else {
      ws.run_labels[i] = ws.run_labels[std::size_t(root)];
    }
    ws.sizes[std::size_t(ws.run_labels[i] - 1)] += ws.runs[i].end - ws.runs[i].begin;
  }
  return label;
}
}  // namespace components_detail

/// Labels the set pixels of `mask` (width × height) into ws.labels / ws.sizes; returns the number of
/// components. Components are numbered in raster order of their first (top-left-most) pixel.
inline int label_components(std::span<const std::uint8_t> mask, int width, int height, Connectivity connectivity,
                            ComponentWorkspace& ws) {
  const int count = components_detail::label_runs(mask, width, height, connectivity, ws, PixelBox{0, 0, width, height});
  ws.labels.assign(mask.size(), 0);
  for (std::size_t i = 0; i < ws.runs.size(); ++i) {
    const auto& r = ws.runs[i];
    std::fill_n(ws.labels.begin() + std::ptrdiff_t(std::size_t(r.row) * std::size_t(width) + std::size_t(r.begin)),
                r.end - r.begin, ws.run_labels[i]);
  }
  return count;
}

/// Clears every set pixel of `mask` outside its largest component (ties: the first in raster order);
/// returns that component's size (0 when the mask is empty). With `within`, only the pixels inside
/// that box are looked at (pass the bounding box of the set pixels to skip the empty rest of the
/// image); set pixels outside it are left as they are. With `kept_box`, the tight bounding box of
/// the kept component is written there (an empty box {0, 0, 0, 0} when the mask is empty).
/// ws.labels is not filled.
inline int keep_largest_component(std::span<std::uint8_t> mask, int width, int height, Connectivity connectivity,
                                  ComponentWorkspace& ws, std::optional<PixelBox> within = std::nullopt,
                                  PixelBox* kept_box = nullptr) {
  const int count = components_detail::label_runs(mask, width, height, connectivity, ws,
                                                  within.value_or(PixelBox{0, 0, width, height}));
  if (kept_box) *kept_box = PixelBox{0, 0, 0, 0};
  if (count == 0) return 0;
  std::int32_t best = 0;
  for (std::int32_t k = 1; k < count; ++k)
    if (ws.sizes[std::size_t(k)] > ws.sizes[std::size_t(best)]) best = k;
  const std::int32_t keep = best + 1;
  PixelBox box{width, height, 0, 0};
  for (std::size_t i = 0; i < ws.runs.size(); ++i) {
    const auto& r = ws.runs[i];
    const bool kept = ws.run_labels[i] == keep;
    if (kept) box = {std::min(box.u0, r.begin), std::min(box.v0, r.row), std::max(box.u1, r.end), std::max(box.v1, r.row + 1)};
    std::memset(mask.data() + std::size_t(r.row) * std::size_t(width) + std::size_t(r.begin), kept ? 1 : 0,
                std::size_t(r.end - r.begin));
  }
  if (kept_box) *kept_box = box;
  return ws.sizes[std::size_t(best)];
}

}  // namespace liex
