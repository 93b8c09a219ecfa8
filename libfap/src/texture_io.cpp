// The textures section of the FAP table file: the frame, then per expression the log ratio as
// 16-bit integers (x kRatioScale) and the mouth interior as 8-bit colour (x kInteriorScale).
#include "texture_io.hpp"

#include <cmath>

#include "mien/core/error.hpp"
#include "mien/core/yaml_file.hpp"

namespace mien::fap::detail {
namespace {

constexpr double kRatioScale = 4096.0;   // log ratio units per stored integer: 1 / 4096
constexpr double kInteriorScale = 64.0;  // colour / face luma of 4 is stored as 256 (saturates)
constexpr int kMaxSide = 4096;           // texture pixels per side a file may declare

// Reads a matrix node after checking its declared size and type, before OpenCV allocates it.
cv::Mat bounded_matrix(const cv::FileNode& n, const std::string& path, const std::string& key,
                       cv::Size expected, int type) {
  const cv::FileNode m = n[key];
  if (m.empty() || !m.isMap()) throw FormatError(path + ": texture key '" + key + "' is missing");
  const cv::FileNode rows = m["rows"], cols = m["cols"];
  if (!rows.isInt() || !cols.isInt() || int(rows) != expected.height ||
      int(cols) != expected.width) {
    throw FormatError(path + ": texture key '" + key + "' is not a " +
                      std::to_string(expected.width) + "x" + std::to_string(expected.height) +
                      " matrix");
  }
  cv::Mat out;
  try {
    m >> out;
  } catch (const cv::Exception&) {
    throw FormatError(path + ": texture key '" + key + "' is not a matrix");
  }
  if (out.type() != type || out.size() != expected)
    throw FormatError(path + ": texture key '" + key + "' has the wrong element type or size");
  return out;
}

int side(const YamlReader& r, const std::string& key) {
  const int v = r.integer(key);
  if (v < 1 || v > kMaxSide) {
    throw FormatError(r.path() + ": key '" + key + "' out of range: " + std::to_string(v) +
                      " (1.." + std::to_string(kMaxSide) + ")");
  }
  return v;
}

}  // namespace

void write_textures(cv::FileStorage& fs, const TextureModel& t) {
  fs << "textures"
     << "{";
  fs << "x0" << t.frame.x0 << "y0" << t.frame.y0 << "scale" << t.frame.scale << "width"
     << t.frame.size.width << "height" << t.frame.size.height;
  // Absent in tables written before it: their interiors are relative to the face's mean luma.
  fs << "interior_reference"
     << (t.interior_reference == InteriorReference::kEyeWhiteColour ? "eye_white_colour"
         : t.interior_reference == InteriorReference::kEyeWhites    ? "eye_whites"
                                                                    : "face");
  // Absent in tables written before it: they were learned with TextureModel's defaults.
  fs << "ratio_max_darken" << t.max_darken << "ratio_max_brighten" << t.max_brighten;
  // Absent in tables written before 2026-12-19: their ratios were clamped.
  fs << "ratio_bound" << to_string(t.ratio_bound);
  fs << "expressions"
     << "[";
  for (const auto& e : t.expressions) {
    fs << "{"
       << "name" << e.name << "n_pairs" << e.n_pairs << "n_open" << e.n_open;
    cv::Mat ratio;
    e.log_ratio.convertTo(ratio, CV_16S, kRatioScale);
    fs << "log_ratio" << ratio;
    if (!e.interior.empty()) {
      fs << "interior_x" << e.interior_box.x << "interior_y" << e.interior_box.y << "interior_width"
         << e.interior_box.width << "interior_height" << e.interior_box.height;
      cv::Mat interior;
      e.interior.convertTo(interior, CV_8UC3, kInteriorScale);
      fs << "interior" << interior;
    }
    fs << "}";
  }
  fs << "]"
     << "}";
}

TextureModel read_textures(const cv::FileNode& node, const std::string& path) {
  TextureModel t;
  if (node.empty()) return t;
  if (!node.isMap()) throw FormatError(path + ": key 'textures' must be a map");
  const YamlReader r(node, path);
  t.frame.x0 = r.real("x0");
  t.frame.y0 = r.real("y0");
  t.frame.scale = r.real("scale");
  if (!(t.frame.scale > 0 && t.frame.scale <= 8) || !std::isfinite(t.frame.x0) ||
      !std::isfinite(t.frame.y0))
    throw FormatError(path + ": the texture frame's origin or scale is out of range");
  t.frame.size = cv::Size(side(r, "width"), side(r, "height"));
  t.interior_reference = InteriorReference::kFace;
  if (!node["interior_reference"].empty()) {
    const std::string ref = r.str("interior_reference");
    if (ref == "eye_white_colour")
      t.interior_reference = InteriorReference::kEyeWhiteColour;
    else if (ref == "eye_whites")
      t.interior_reference = InteriorReference::kEyeWhites;
    else if (ref != "face")
      throw FormatError(path +
                        ": key 'textures.interior_reference' must be eye_white_colour, eye_whites "
                        "or face, not '" +
                        ref + "'");
  }
  if (!node["ratio_max_darken"].empty() || !node["ratio_max_brighten"].empty()) {
    t.max_darken = r.real("ratio_max_darken");
    t.max_brighten = r.real("ratio_max_brighten");
    if (!(t.max_darken >= 0 && t.max_darken <= 3 && t.max_brighten >= 0 && t.max_brighten <= 3))
      throw FormatError(path + ": the ratio bounds must lie in [0, 3]");
  }
  t.ratio_bound = RatioBound::kHard;
  if (!node["ratio_bound"].empty()) {
    const std::string bound = r.str("ratio_bound");
    try {
      t.ratio_bound = ratio_bound_from_string(bound);
    } catch (const InvalidArgument&) {
      throw FormatError(path + ": key 'textures.ratio_bound' must be one of " +
                        enum_choices(kRatioBoundNames) + ", not '" + bound + "'");
    }
  }
  const cv::FileNode list = r.node("expressions");
  if (!list.isSeq()) throw FormatError(path + ": key 'textures.expressions' must be a list");
  for (const auto& item : list) {
    const YamlReader er(item, path);
    ExpressionTexture e;
    e.name = er.str("name");
    e.n_pairs = er.integer("n_pairs");
    e.n_open = er.integer("n_open");
    cv::Mat ratio = bounded_matrix(item, path, "log_ratio", t.frame.size, CV_16S);
    ratio.convertTo(e.log_ratio, CV_32F, 1.0 / kRatioScale);
    if (!item["interior"].empty()) {
      e.interior_box = cv::Rect(er.integer("interior_x"), er.integer("interior_y"),
                                er.integer("interior_width"), er.integer("interior_height"));
      const cv::Rect frame(0, 0, t.frame.size.width, t.frame.size.height);
      if (e.interior_box.area() <= 0 || (e.interior_box & frame) != e.interior_box)
        throw FormatError(path + ": the interior box of '" + e.name + "' lies outside its frame");
      cv::Mat interior = bounded_matrix(item, path, "interior", e.interior_box.size(), CV_8UC3);
      interior.convertTo(e.interior, CV_32FC3, 1.0 / kInteriorScale);
    }
    t.expressions.push_back(std::move(e));
  }
  return t;
}

}  // namespace mien::fap::detail
