// JSON encodings of liex's evaluation reports shared by the example programs.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include <liex/eval/joint_error.hpp>
#include <liex/io/svg_plot.hpp>

namespace liex_cli {

/// `mean_joint_error_mm`, `per_joint_mm`, and the cumulative curves `frac_max_within_mm`,
/// `frac_mean_within_mm` keyed by distance in mm.
inline nlohmann::ordered_json error_report_json(const liex::JointErrorReport& r) {
  nlohmann::ordered_json doc;
  doc["frames"] = r.frames;
  doc["mean_joint_error_mm"] = r.mean_joint_error_mm;
  doc["per_joint_mm"] = r.per_joint_mm;
  nlohmann::ordered_json fmax, fmean;
  for (std::size_t i = 0; i < r.distances_mm.size(); ++i) {
    const std::string key = liex::svg_detail::fmt(r.distances_mm[i]);
    fmax[key] = r.frac_max_within[i];
    fmean[key] = r.frac_mean_within[i];
  }
  doc["frac_max_within_mm"] = fmax;
  doc["frac_mean_within_mm"] = fmean;
  return doc;
}

}  // namespace liex_cli
