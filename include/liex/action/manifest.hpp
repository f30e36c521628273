// Action dataset manifests: a CSV file listing pose-sequence files with their action label and the
// subject (actor, animal) performing it.
//
//   sequence,label,subject
//   sequences/s01_e01_walk.txt,walk,1
//   "sequences/with, comma.txt",wave,2
//
// The first non-blank line is the header and must name the columns sequence, label and subject (in
// any order; further columns are ignored). Fields are comma-separated, surrounding spaces are
// trimmed, a field may be double-quoted ("" inside quotes is a literal quote); blank lines and lines
// starting with '#' are skipped. `sequence` is a pose-sequence file (io/pose_sequence.hpp) relative
// to the manifest's folder (or absolute). Errors throw std::runtime_error naming the file and line.
#pragma once

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace liex {

struct ActionManifestEntry {
  std::string sequence;          ///< as written in the manifest
  std::filesystem::path path;    ///< resolved against the manifest's folder
  std::string label;
  std::string subject;
  int line = 0;                  ///< 1-based line in the manifest (0 when built in code)
};

namespace manifest_detail {

[[noreturn]] inline void fail(const std::string& source, int line, const std::string& what) {
  throw std::runtime_error("manifest '" + source + "'" + (line > 0 ? ", line " + std::to_string(line) : std::string()) +
                           ": " + what);
}

inline std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

/// Splits one CSV line (RFC 4180 quoting within a line).
inline std::vector<std::string> split(const std::string& line, const std::string& source, int line_no) {
  std::vector<std::string> fields;
  std::string cur;
  std::size_t i = 0;
  for (;;) {
    // Leading spaces, then either a quoted or a plain field.
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    cur.clear();
    if (i < line.size() && line[i] == '"') {
      ++i;
      bool closed = false;
      while (i < line.size()) {
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            cur += '"';
            i += 2;
            continue;
          }
          closed = true;
          ++i;
          break;
        }
        cur += line[i++];
      }
      if (!closed) fail(source, line_no, "unterminated quoted field");
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
      if (i < line.size() && line[i] != ',') fail(source, line_no, "text after a closing quote");
      fields.push_back(cur);
    } else {
      const std::size_t e = line.find(',', i);
      fields.push_back(trim(line.substr(i, e == std::string::npos ? std::string::npos : e - i)));
      i = e == std::string::npos ? line.size() : e;
    }
    if (i >= line.size()) break;
    ++i;  // the comma
    if (i == line.size()) {
      fields.emplace_back();
      break;
    }
  }
  return fields;
}

inline std::string quote(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos && trim(s) == s) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace manifest_detail

/// Parses manifest text; `folder` resolves relative sequence paths, `source` names it in errors.
inline std::vector<ActionManifestEntry> parse_action_manifest(const std::string& text, const std::filesystem::path& folder,
                                                              const std::string& source = "<text>") {
  using manifest_detail::fail;
  std::vector<ActionManifestEntry> out;
  std::istringstream in(text);
  std::string line;
  int line_no = 0, col_seq = -1, col_label = -1, col_subject = -1;
  std::size_t columns = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = manifest_detail::trim(line);
    if (t.empty() || t[0] == '#') continue;
    const auto fields = manifest_detail::split(line, source, line_no);
    if (!have_header) {
      for (std::size_t c = 0; c < fields.size(); ++c) {
        const std::string& h = fields[c];
        int* slot = h == "sequence" ? &col_seq : h == "label" ? &col_label : h == "subject" ? &col_subject : nullptr;
        if (!slot) continue;
        if (*slot >= 0) fail(source, line_no, "column '" + h + "' appears twice in the header");
        *slot = static_cast<int>(c);
      }
      if (col_seq < 0 || col_label < 0 || col_subject < 0)
        fail(source, line_no, "the header must name the columns sequence,label,subject (got '" + t + "')");
      columns = fields.size();
      have_header = true;
      continue;
    }
    if (fields.size() != columns)
      fail(source, line_no, std::to_string(fields.size()) + " fields, the header has " + std::to_string(columns));
    ActionManifestEntry e;
    e.sequence = fields[static_cast<std::size_t>(col_seq)];
    e.label = fields[static_cast<std::size_t>(col_label)];
    e.subject = fields[static_cast<std::size_t>(col_subject)];
    e.line = line_no;
    if (e.sequence.empty()) fail(source, line_no, "empty sequence path");
    if (e.label.empty()) fail(source, line_no, "empty label");
    if (e.subject.empty()) fail(source, line_no, "empty subject");
    const std::filesystem::path p(e.sequence);
    e.path = p.is_absolute() ? p : folder / p;
    out.push_back(std::move(e));
  }
  if (!have_header) fail(source, 0, "empty (no header line sequence,label,subject)");
  return out;
}

/// Reads a manifest file (sequence paths resolved against its folder).
inline std::vector<ActionManifestEntry> read_action_manifest(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) manifest_detail::fail(path.string(), 0, "cannot open the file");
  std::ostringstream ss;
  ss << f.rdbuf();
  return parse_action_manifest(ss.str(), path.parent_path(), path.string());
}

/// Writes a manifest (entries' `sequence` fields as given, quoted where needed).
inline void write_action_manifest(const std::filesystem::path& path, const std::vector<ActionManifestEntry>& entries) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("manifest '" + path.string() + "': cannot open for writing");
  f << "sequence,label,subject\n";
  for (const auto& e : entries)
    f << manifest_detail::quote(e.sequence) << ',' << manifest_detail::quote(e.label) << ','
      << manifest_detail::quote(e.subject) << '\n';
  if (!f) throw std::runtime_error("manifest '" + path.string() + "': write failed");
}

}  // namespace liex
