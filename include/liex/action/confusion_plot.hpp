// The confusion matrix of an action-recognition run as aligned text and as an SVG heat map (cells
// shaded by the row-normalised rate, i.e. the fraction of each true class predicted as each class,
// and labelled with the counts).
#pragma once

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "liex/action/metrics.hpp"
#include "liex/io/svg_plot.hpp"

namespace liex {

/// Rows = true class, columns = predicted class (numbered as in the row labels), then the per-class
/// precision / recall / F1 table.
inline std::string format_confusion_text(const ActionMetrics& m) {
  const int k = static_cast<int>(m.classes.size());
  std::size_t w = 10;
  for (const auto& c : m.classes) w = std::max(w, c.size());
  std::ostringstream o;
  char buf[256];
  o << "confusion matrix (rows: true class, columns: predicted class)\n";
  o << std::string(w + 5, ' ');
  for (int c = 0; c < k; ++c) {
    std::snprintf(buf, sizeof buf, "%5d", c + 1);
    o << buf;
  }
  o << "\n";
  for (int r = 0; r < k; ++r) {
    std::snprintf(buf, sizeof buf, "%3d ", r + 1);
    o << buf << m.classes[static_cast<std::size_t>(r)] << std::string(w + 1 - m.classes[static_cast<std::size_t>(r)].size(), ' ');
    for (int c = 0; c < k; ++c) {
      std::snprintf(buf, sizeof buf, "%5d", m.confusion(r, c));
      o << buf;
    }
    o << "\n";
  }
  o << "\n" << std::string(w + 5, ' ') << "precision  recall      F1  support\n";
  for (int r = 0; r < k; ++r) {
    const ClassScores& s = m.per_class[static_cast<std::size_t>(r)];
    std::snprintf(buf, sizeof buf, "%3d ", r + 1);
    o << buf << m.classes[static_cast<std::size_t>(r)] << std::string(w + 1 - m.classes[static_cast<std::size_t>(r)].size(), ' ');
    std::snprintf(buf, sizeof buf, "%9.3f %7.3f %7.3f %8d\n", s.precision, s.recall, s.f1, s.support);
    o << buf;
  }
  std::snprintf(buf, sizeof buf, "accuracy %.4f (%d / %d), mean class accuracy %.4f, macro F1 %.4f\n", m.accuracy,
                m.correct, m.total, m.mean_class_accuracy, m.macro_f1);
  o << "\n" << buf;
  return o.str();
}

/// The heat map as an SVG document.
inline std::string render_confusion_svg(const ActionMetrics& m, const std::string& title) {
  using svg_detail::escape;
  const int k = static_cast<int>(m.classes.size());
  std::size_t longest = 4;
  for (const auto& c : m.classes) longest = std::max(longest, c.size());
  const double cell = 44, label_w = 16 + 7.0 * static_cast<double>(longest), top = 60 + 7.0 * static_cast<double>(longest);
  const double width = label_w + cell * k + 30, height = top + cell * k + 60;
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<text x=\"" << width / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" << escape(title) << "</text>\n";
  char acc[128];
  std::snprintf(acc, sizeof acc, "accuracy %.2f%% (%d / %d)", 100.0 * m.accuracy, m.correct, m.total);
  o << "<text x=\"" << width / 2 << "\" y=\"40\" text-anchor=\"middle\">" << acc << "</text>\n";
  for (int r = 0; r < k; ++r) {
    const int row_sum = m.confusion.row(r).sum();
    for (int c = 0; c < k; ++c) {
      const double rate = row_sum > 0 ? static_cast<double>(m.confusion(r, c)) / row_sum : 0.0;
      // White → dark blue with the rate.
      const int red = static_cast<int>(std::lround(255 - 225 * rate)), green = static_cast<int>(std::lround(255 - 165 * rate));
      const double x = label_w + cell * c, y = top + cell * r;
      o << "<rect x=\"" << x << "\" y=\"" << y << "\" width=\"" << cell << "\" height=\"" << cell << "\" fill=\"rgb("
        << red << "," << green << ",255)\" stroke=\"#999\"/>";
      if (m.confusion(r, c) > 0)
        o << "<text x=\"" << x + cell / 2 << "\" y=\"" << y + cell / 2 + 4 << "\" text-anchor=\"middle\" fill=\""
          << (rate > 0.55 ? "white" : "black") << "\">" << m.confusion(r, c) << "</text>";
      o << "\n";
    }
    o << "<text x=\"" << label_w - 6 << "\" y=\"" << top + cell * r + cell / 2 + 4 << "\" text-anchor=\"end\">"
      << escape(m.classes[static_cast<std::size_t>(r)]) << "</text>\n";
  }
  for (int c = 0; c < k; ++c) {
    const double x = label_w + cell * c + cell / 2 + 4, y = top - 6;
    o << "<text transform=\"translate(" << x << "," << y << ") rotate(-60)\">"
      << escape(m.classes[static_cast<std::size_t>(c)]) << "</text>\n";
  }
  o << "<text x=\"" << label_w + cell * k / 2 << "\" y=\"" << top + cell * k + 30
    << "\" text-anchor=\"middle\">predicted class (rows: true class; shade: fraction of the row)</text>\n";
  o << "</svg>\n";
  return o.str();
}

/// Writes the heat map; throws std::runtime_error naming the file when it cannot.
inline void write_confusion_svg(const std::filesystem::path& path, const ActionMetrics& m, const std::string& title) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error(path.string() + ": cannot open for writing");
  f << render_confusion_svg(m, title);
  if (!f) throw std::runtime_error(path.string() + ": write failed");
}

}  // namespace liex
