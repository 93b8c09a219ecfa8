#include "mien/shape/landmark_io.hpp"

#include <tinyxml2.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "mien/atomic_file.hpp"
#include "mien/error.hpp"

namespace fs = std::filesystem;

namespace mien::shape {
namespace {

// 300-W files are 1-based (the top-left pixel centre is (1,1)); memory is 0-based. This constant
// is the one place the two conventions meet.
constexpr double kPtsOrigin = 1.0;

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

[[noreturn]] void bad_line(const std::string& path, int line, const std::string& why) {
  throw FormatError(path + ":" + std::to_string(line) + ": " + why);
}

bool parse_xy(const std::string& line, double& x, double& y) {
  std::istringstream in(line);
  in.imbue(std::locale::classic());
  std::string rest;
  if (!(in >> x >> y)) return false;
  return !(in >> rest);
}

std::string resolve(const fs::path& base, const std::string& p) {
  const fs::path q(p);
  return q.is_absolute() ? q.string() : (base / q).lexically_normal().string();
}

}  // namespace

Shape read_pts(const std::string& path, int expected_points) {
  std::ifstream in(path);
  if (!in)
    throw IoError(path +
                  ": cannot open: " + (fs::exists(path) ? "permission denied" : "no such file"));
  std::vector<std::pair<double, double>> pts;
  int declared = -1, line_no = 0;
  bool in_braces = false, saw_header = false, closed = false;
  std::string line;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty()) continue;
    if (closed) bad_line(path, line_no, "text after the closing '}'");
    if (t.rfind("version:", 0) == 0) {
      saw_header = true;
      continue;
    }
    if (t.rfind("n_points:", 0) == 0) {
      saw_header = true;
      try {
        size_t used = 0;
        const std::string v = trim(t.substr(9));
        declared = std::stoi(v, &used);
        if (used != v.size() || declared < 0) throw std::invalid_argument("n");
      } catch (const std::exception&) {
        bad_line(path, line_no, "n_points is not a count: '" + t + "'");
      }
      continue;
    }
    if (t == "{") {
      if (in_braces || !pts.empty()) bad_line(path, line_no, "unexpected '{'");
      in_braces = true;
      continue;
    }
    if (t == "}") {
      if (!in_braces) bad_line(path, line_no, "'}' without '{'");
      in_braces = false;
      closed = true;
      continue;
    }
    if (saw_header && !in_braces) bad_line(path, line_no, "point outside '{ }'");
    double x = 0, y = 0;
    if (!parse_xy(t, x, y)) bad_line(path, line_no, "expected 'x y', got '" + t + "'");
    if (!std::isfinite(x) || !std::isfinite(y)) bad_line(path, line_no, "coordinate is not finite");
    pts.emplace_back(x - kPtsOrigin, y - kPtsOrigin);
  }
  if (in_braces) throw FormatError(path + ": truncated: no closing '}'");
  if (saw_header && !closed) throw FormatError(path + ": truncated: no point block");
  if (declared >= 0 && declared != static_cast<int>(pts.size())) {
    throw FormatError(path + ": n_points says " + std::to_string(declared) + " but the file has " +
                      std::to_string(pts.size()) + " points");
  }
  if (pts.empty()) throw FormatError(path + ": no points");
  if (expected_points > 0 && static_cast<int>(pts.size()) != expected_points) {
    throw FormatError(path + ": has " + std::to_string(pts.size()) + " points, expected " +
                      std::to_string(expected_points));
  }
  Shape s(static_cast<int>(pts.size()));
  for (size_t i = 0; i < pts.size(); ++i) s.set(static_cast<int>(i), pts[i].first, pts[i].second);
  return s;
}

void write_pts(const std::string& path, const Shape& shape) {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out << "version: 1\nn_points: " << shape.size() << "\n{\n" << std::fixed << std::setprecision(3);
  for (int i = 0; i < shape.size(); ++i) {
    out << shape.x(i) + kPtsOrigin << ' ' << shape.y(i) + kPtsOrigin << '\n';
  }
  out << "}\n";
  write_text_atomically(path, out.str());
}

std::vector<ImglabImage> read_imglab(const std::string& path) {
  tinyxml2::XMLDocument doc;
  if (!fs::exists(path)) throw IoError(path + ": cannot open: no such file");
  if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) {
    throw FormatError(path + ": not valid XML: " + (doc.ErrorStr() ? doc.ErrorStr() : "?"));
  }
  const auto* dataset = doc.FirstChildElement("dataset");
  const auto* images = dataset ? dataset->FirstChildElement("images") : nullptr;
  if (!images) throw FormatError(path + ": not an imglab dataset (no <dataset><images>)");
  std::vector<ImglabImage> out;
  for (const auto* im = images->FirstChildElement("image"); im;
       im = im->NextSiblingElement("image")) {
    ImglabImage image;
    const char* file = im->Attribute("file");
    if (!file)
      throw FormatError(path + ":" + std::to_string(im->GetLineNum()) + ": <image> without file");
    image.file = file;
    for (const auto* b = im->FirstChildElement("box"); b; b = b->NextSiblingElement("box")) {
      ImglabBox box;
      double top = 0, left = 0, width = 0, height = 0;
      if (b->QueryDoubleAttribute("top", &top) || b->QueryDoubleAttribute("left", &left) ||
          b->QueryDoubleAttribute("width", &width) || b->QueryDoubleAttribute("height", &height)) {
        throw FormatError(path + ":" + std::to_string(b->GetLineNum()) +
                          ": <box> needs numeric top, left, width, height");
      }
      box.box = {left, top, width, height};
      box.ignore = b->BoolAttribute("ignore", false);
      std::vector<std::pair<int, cv::Point2d>> parts;
      int max_index = -1;
      for (const auto* p = b->FirstChildElement("part"); p; p = p->NextSiblingElement("part")) {
        const char* name = p->Attribute("name");
        double x = 0, y = 0;
        int index = -1;
        try {
          index = name ? std::stoi(name) : -1;
        } catch (const std::exception&) {
        }
        if (index < 0 || p->QueryDoubleAttribute("x", &x) || p->QueryDoubleAttribute("y", &y)) {
          throw FormatError(path + ":" + std::to_string(p->GetLineNum()) +
                            ": <part> needs a numeric name and x, y");
        }
        parts.emplace_back(index, cv::Point2d(x, y));
        max_index = std::max(max_index, index);
      }
      if (max_index >= 0) {
        box.parts = Shape(max_index + 1);
        box.parts.points().setConstant(std::nan(""));
        for (const auto& [i, p] : parts) box.parts.set(i, p.x, p.y);
      }
      image.boxes.push_back(std::move(box));
    }
    out.push_back(std::move(image));
  }
  return out;
}

void write_imglab(const std::string& path, const std::vector<ImglabImage>& images,
                  const std::string& name) {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out << "<?xml version='1.0' encoding='ISO-8859-1'?>\n<dataset>\n<name>" << name
      << "</name>\n<images>\n";
  for (const auto& im : images) {
    out << "  <image file='" << im.file << "'>\n";
    for (const auto& b : im.boxes) {
      out << "    <box top='" << std::lround(b.box.y) << "' left='" << std::lround(b.box.x)
          << "' width='" << std::lround(b.box.width) << "' height='" << std::lround(b.box.height)
          << "'" << (b.ignore ? " ignore='1'" : "") << ">\n";
      for (int i = 0; i < b.parts.size(); ++i) {
        if (!std::isfinite(b.parts.x(i))) continue;
        char idx[16];
        std::snprintf(idx, sizeof idx, "%02d", i);
        out << "      <part name='" << idx << "' x='" << std::lround(b.parts.x(i)) << "' y='"
            << std::lround(b.parts.y(i)) << "'/>\n";
      }
      out << "    </box>\n";
    }
    out << "  </image>\n";
  }
  out << "</images>\n</dataset>\n";
  write_text_atomically(path, out.str());
}

bool is_image_path(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  static const char* kExts[] = {".jpg", ".jpeg", ".png", ".bmp", ".ppm", ".pgm", ".tif", ".tiff"};
  return std::any_of(std::begin(kExts), std::end(kExts), [&](const char* e) { return ext == e; });
}

std::string file_stem(const std::string& path) { return fs::path(path).stem().string(); }

std::vector<ListEntry> read_list(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    throw IoError(path +
                  ": cannot open: " + (fs::exists(path) ? "permission denied" : "no such file"));
  const fs::path base = fs::path(path).parent_path();
  std::vector<ListEntry> out;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    std::istringstream fields(t);
    ListEntry e;
    std::string image, marks, extra;
    fields >> image >> marks >> extra;
    if (!extra.empty()) bad_line(path, line_no, "expected 'image [landmarks]', got '" + t + "'");
    e.image = resolve(base, image);
    if (!marks.empty()) e.landmarks = resolve(base, marks);
    out.push_back(std::move(e));
  }
  return out;
}

std::vector<ListEntry> scan_image_dir(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw IoError(dir + ": not a folder");
  std::vector<ListEntry> out;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (!entry.is_regular_file() || !is_image_path(entry.path().string())) continue;
    ListEntry e;
    e.image = entry.path().string();
    fs::path pts = entry.path();
    pts.replace_extension(".pts");
    if (fs::exists(pts)) e.landmarks = pts.string();
    out.push_back(std::move(e));
  }
  if (ec) throw IoError(dir + ": cannot list: " + ec.message());
  std::sort(out.begin(), out.end(),
            [](const ListEntry& a, const ListEntry& b) { return a.image < b.image; });
  return out;
}

std::vector<ListEntry> read_dataset(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return scan_image_dir(path);
  if (!fs::exists(path, ec)) throw IoError(path + ": no such file or folder");
  if (fs::path(path).extension() == ".xml") {
    const fs::path base = fs::path(path).parent_path();
    std::vector<ListEntry> out;
    for (const auto& im : read_imglab(path)) {
      ListEntry e;
      e.image = resolve(base, im.file);
      for (const auto& b : im.boxes) {
        if (!b.ignore && !b.parts.empty()) {
          e.shape = b.parts;
          break;
        }
      }
      out.push_back(std::move(e));
    }
    return out;
  }
  return read_list(path);
}

std::optional<Shape> load_landmarks(const ListEntry& e, int expected_points) {
  if (e.shape) {
    if (expected_points > 0 && e.shape->size() != expected_points) {
      throw FormatError(e.image + ": inline landmarks have " + std::to_string(e.shape->size()) +
                        " points, expected " + std::to_string(expected_points));
    }
    if (!e.shape->all_finite()) throw FormatError(e.image + ": inline landmarks are incomplete");
    return e.shape;
  }
  std::string pts = e.landmarks;
  if (pts.empty()) {
    fs::path p(e.image);
    p.replace_extension(".pts");
    if (!fs::exists(p)) return std::nullopt;
    pts = p.string();
  }
  return read_pts(pts, expected_points);
}

}  // namespace mien::shape
