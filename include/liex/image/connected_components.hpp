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
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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
/// Bit i of the result is set iff p[i] != 0, for the 64 bytes at p.
inline std::uint64_t set_bits_64(const std::uint8_t* p) {
  std::uint64_t bits = 0;
#if defined(__SSE2__)
  const __m128i zero = _mm_setzero_si128();
  for (int k = 0; k < 4; ++k) {
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 16 * k));
    const auto clear = static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpeq_epi8(v, zero)));
    bits |= static_cast<std::uint64_t>(~clear & 0xFFFFu) << (16 * k);
  }
#else
  for (int i = 0; i < 64; ++i) bits |= static_cast<std::uint64_t>(p[i] != 0) << i;
#endif
  return bits;
}

/// Calls emit(begin, end) for each run [begin, end) of set (non-zero) bytes of row[u0, u1), left to
/// right. The row is read as 64-pixel bit words whose run starts and ends are the set bits of
/// word ^ (word << 1 | carry), visited in order with countr_zero: one step per run boundary instead
/// of a data-dependent branch per pixel or per byte group, which a speckled mask (a noisy floor just
/// inside the depth range) mispredicts at random.
template <class Emit>
inline void for_each_run(const std::uint8_t* row, int u0, int u1, Emit&& emit) {
  int begin = -1;  // the open run's first pixel; -1: none open
  for (int base = u0; base < u1; base += 64) {
    const int n = std::min(64, u1 - base);
    std::uint64_t bits = 0;
    if (n == 64) {
      bits = set_bits_64(row + base);
    } else {
      for (int i = 0; i < n; ++i) bits |= static_cast<std::uint64_t>(row[base + i] != 0) << i;
    }
    // Bit i: pixel i differs from pixel i − 1 (a start if set, an end if clear). A run reaching
    // the end of a full word stays open (its end is found in the next word or at u1); one
    // reaching u1 inside a partial word ends at bit n.
    std::uint64_t boundaries = bits ^ ((bits << 1) | (begin >= 0 ? 1u : 0u));
    while (boundaries) {
      const int t = std::countr_zero(boundaries);
      boundaries &= boundaries - 1;
      if (begin < 0) {
        begin = base + t;
      } else {
        emit(begin, base + t);
        begin = -1;
      }
    }
  }
  if (begin >= 0) emit(begin, u1);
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
    for_each_run(row, box.u0, box.u1, [&](int b, int e) {
      const auto self = static_cast<std::int32_t>(ws.runs.size());
      ws.runs.push_back({v, b, e, self});
      // Runs above that end before this one starts (less the diagonal) overlap no later run either.
      while (k < prev_last && ws.runs[k].end + d <= b) ++k;
      for (std::size_t j = k; j < prev_last && ws.runs[j].begin < e + d; ++j) join(ws.runs, self, static_cast<std::int32_t>(j));
    });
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
