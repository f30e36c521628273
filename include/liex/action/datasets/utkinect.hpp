// UTKinect-Action3D (Xia et al. 2012) → the generic action format (conversion.hpp).
//
// Input folder: joints_sSS_eEE.txt (per line: a frame id, then 20 joints × x y z in metres, Kinect
// SDK v1 order: HipCenter, Spine, ShoulderCenter, Head, ShoulderL, ElbowL, WristL, HandL, ShoulderR,
// ElbowR, WristR, HandR, HipL, KneeL, AnkleL, FootL, HipR, KneeR, AnkleR, FootR — the joint order of
// data/skeletons/kinect_sdk20.json) and actionLabel.txt (per sequence "sSS_eEE", then one line per
// action "label: start end" in frame ids).
// Output: sequences/sSS_eEE_<label>.txt with the frames whose id lies in [start, end] (inclusive), in
// millimetres; subject = SS as an integer (1 … 10). Frame ids that repeat are de-duplicated (the
// first occurrence is kept) and frames are ordered by id; a segment given as NaN (s10_e02 carry in
// the published labels) or holding no frame is skipped with a warning. The published release yields
// 10 subjects × 2 sessions × 10 actions − 1 = 199 sequences.
#pragma once

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "liex/action/datasets/conversion.hpp"

namespace liex {

struct UtkinectOptions : ConvertOptions {
  std::string labels_file = "actionLabel.txt";  ///< or actionLabel_modified.txt (corrected segments)
};

namespace utkinect_detail {

struct Frames {
  std::vector<long long> ids;       // increasing, unique
  std::vector<std::vector<double>> joints;  // 60 values each (metres)
};

inline Frames read_joints(const std::filesystem::path& path, int& duplicates) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("UTKinect: cannot open '" + path.string() + "'");
  std::map<long long, std::vector<double>> by_id;
  std::string line;
  std::vector<double> v;
  int line_no = 0;
  duplicates = 0;
  while (std::getline(f, line)) {
    ++line_no;
    convert_detail::parse_numbers(line, v, path.string(), line_no);
    if (v.empty()) continue;
    if (v.size() != 61)
      throw std::runtime_error("UTKinect '" + path.string() + "', line " + std::to_string(line_no) + ": " +
                               std::to_string(v.size()) + " values, expected a frame id and 20 × 3 coordinates");
    const auto id = static_cast<long long>(std::llround(v[0]));
    if (by_id.count(id)) {
      ++duplicates;
      continue;
    }
    by_id.emplace(id, std::vector<double>(v.begin() + 1, v.end()));
  }
  Frames fr;
  for (auto& [id, j] : by_id) {
    fr.ids.push_back(id);
    fr.joints.push_back(std::move(j));
  }
  return fr;
}

struct Segment {
  std::string sequence, label;
  std::string start, end;  // as written (may be NaN)
  int line = 0;
};

inline std::vector<Segment> read_labels(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("UTKinect: cannot open '" + path.string() + "'");
  std::vector<Segment> out;
  std::string line, current;
  int line_no = 0;
  while (std::getline(f, line)) {
    ++line_no;
    std::istringstream ls(line);
    std::string first;
    if (!(ls >> first)) continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos) {
      current = first;
      continue;
    }
    if (current.empty())
      throw std::runtime_error("UTKinect '" + path.string() + "', line " + std::to_string(line_no) +
                               ": an action before any sequence name");
    Segment s;
    s.sequence = current;
    s.line = line_no;
    std::istringstream head(line.substr(0, colon)), tail(line.substr(colon + 1));
    head >> s.label;
    if (!(tail >> s.start >> s.end) || s.label.empty())
      throw std::runtime_error("UTKinect '" + path.string() + "', line " + std::to_string(line_no) +
                               ": expected 'label: start end'");
    out.push_back(std::move(s));
  }
  return out;
}

inline bool parse_id(const std::string& s, long long& v) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

}  // namespace utkinect_detail

/// Converts the UTKinect folder `data_dir` into `out_dir` (manifest.csv + sequences/).
inline DatasetConversion convert_utkinect(const std::filesystem::path& data_dir, const std::filesystem::path& out_dir,
                                          const UtkinectOptions& options = {}) {
  using namespace utkinect_detail;
  DatasetConversion c;
  c.dataset = "utkinect";
  const auto segments = read_labels(data_dir / options.labels_file);
  std::filesystem::create_directories(out_dir / "sequences");
  std::string loaded_name;
  Frames frames;
  for (const Segment& s : segments) {
    const std::string where = s.sequence + " " + s.label;
    long long a = 0, b = 0;
    if (!parse_id(s.start, a) || !parse_id(s.end, b)) {
      convert_detail::note(options, c, where + ": segment '" + s.start + " " + s.end + "' is not a frame range; skipped");
      continue;
    }
    if (s.sequence != loaded_name) {
      int duplicates = 0;
      frames = read_joints(data_dir / ("joints_" + s.sequence + ".txt"), duplicates);
      loaded_name = s.sequence;
      if (duplicates > 0 && options.log)
        options.log(s.sequence + ": " + std::to_string(duplicates) + " repeated frame ids de-duplicated");
    }
    PoseSequence seq;
    seq.joints = 20;
    std::vector<std::size_t> picked;
    for (std::size_t i = 0; i < frames.ids.size(); ++i)
      if (frames.ids[i] >= std::min(a, b) && frames.ids[i] <= std::max(a, b)) picked.push_back(i);
    if (picked.empty()) {
      convert_detail::note(options, c, where + ": no frame with an id in [" + s.start + ", " + s.end + "]; skipped");
      continue;
    }
    if (a > b) convert_detail::note(options, c, where + ": start " + s.start + " after end " + s.end + "; swapped");
    seq = PoseSequence::zeros(static_cast<int>(picked.size()), 20);
    for (std::size_t k = 0; k < picked.size(); ++k)
      for (int j = 0; j < 20; ++j)
        for (int d = 0; d < 3; ++d)
          seq.points(d, static_cast<Eigen::Index>(k) * 20 + j) = 1000.0 * frames.joints[picked[k]][static_cast<std::size_t>(3 * j + d)];
    const std::string sss = s.sequence.size() >= 3 ? s.sequence.substr(1, 2) : s.sequence;
    long long subject = 0;
    const std::string subject_name = parse_id(sss, subject) ? std::to_string(subject) : s.sequence;
    convert_detail::emit(out_dir, s.sequence + "_" + s.label + ".txt", seq,
                         "UTKinect-Action3D " + s.sequence + " " + s.label + ": frame ids " + std::to_string(frames.ids[picked.front()]) +
                             ".." + std::to_string(frames.ids[picked.back()]) + " (labels " + s.start + ".." + s.end +
                             "), metres converted to mm, Kinect SDK v1 joint order",
                         s.label, subject_name, c);
  }
  convert_detail::finish(out_dir, c);
  return c;
}

}  // namespace liex
