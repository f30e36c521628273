// Shared pieces of the dataset converters (utkinect.hpp, florence3d.hpp): they turn a public
// skeleton dataset into the generic action format — one pose-sequence file per action instance
// (mm, the dataset's joint order) plus a manifest CSV (sequence,label,subject) — under a folder of
// the caller's choice (a build tree, never the repository).
#pragma once

#include <charconv>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "liex/action/manifest.hpp"
#include "liex/io/pose_sequence.hpp"

namespace liex {

struct DatasetConversion {
  std::string dataset;                        ///< "utkinect", "florence3d"
  std::filesystem::path manifest;             ///< the manifest written
  std::vector<ActionManifestEntry> entries;   ///< one per sequence written
  std::vector<std::string> classes;           ///< labels in order of first appearance
  std::vector<std::string> subjects;          ///< subjects in order of first appearance
  std::vector<std::string> warnings;          ///< skipped or repaired input, one line each
  int frames = 0;                             ///< frames written over all sequences
};

struct ConvertOptions {
  /// Called with each warning and progress line as it happens (e.g. print to stderr); may be empty.
  std::function<void(const std::string&)> log;
};

namespace convert_detail {

/// Whitespace-separated numbers of one line ("NaN"/"nan" allowed).
inline void parse_numbers(std::string_view line, std::vector<double>& out, const std::string& source, int line_no) {
  out.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r' || line[i] == ',')) ++i;
    if (i >= line.size()) break;
    std::size_t e = i;
    while (e < line.size() && line[e] != ' ' && line[e] != '\t' && line[e] != '\r' && line[e] != ',') ++e;
    double v = 0.0;
    const char* b = line.data() + i;
    const char* en = line.data() + e;
    if (*b == '+') ++b;
    const auto r = std::from_chars(b, en, v);
    if (r.ec != std::errc() || r.ptr != en)
      throw std::runtime_error("'" + source + "', line " + std::to_string(line_no) + ": not a number '" +
                               std::string(line.substr(i, e - i)) + "'");
    out.push_back(v);
    i = e;
  }
}

inline void add_unique(std::vector<std::string>& list, const std::string& s) {
  for (const auto& x : list)
    if (x == s) return;
  list.push_back(s);
}

inline void note(const ConvertOptions& o, DatasetConversion& c, const std::string& warning) {
  c.warnings.push_back(warning);
  if (o.log) o.log("warning: " + warning);
}

inline std::string zero_pad(long long v, int width) {
  std::string s = std::to_string(v);
  while (static_cast<int>(s.size()) < width) s = "0" + s;
  return s;
}

/// Writes one sequence file under out_dir/sequences and records it.
inline void emit(const std::filesystem::path& out_dir, const std::string& file_name, const PoseSequence& seq,
                 const std::string& comment, const std::string& label, const std::string& subject, DatasetConversion& c) {
  const std::filesystem::path rel = std::filesystem::path("sequences") / file_name;
  write_pose_sequence(out_dir / rel, seq, comment);
  ActionManifestEntry e;
  e.sequence = rel.generic_string();
  e.path = out_dir / rel;
  e.label = label;
  e.subject = subject;
  c.entries.push_back(std::move(e));
  add_unique(c.classes, label);
  add_unique(c.subjects, subject);
  c.frames += seq.frames;
}

inline void finish(const std::filesystem::path& out_dir, DatasetConversion& c) {
  c.manifest = out_dir / "manifest.csv";
  write_action_manifest(c.manifest, c.entries);
}

}  // namespace convert_detail

}  // namespace liex
