// dlib imglab XML datasets (docs/formats.md).
#include <tinyxml2.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "mien/core/atomic_file.hpp"
#include "mien/core/error.hpp"
#include "mien/core/xml_text.hpp"
#include "mien/shape/landmark_io.hpp"

namespace fs = std::filesystem;

namespace mien::shape {
namespace {

// Landmark schemes have tens to a few hundred points.
constexpr int kMaxPartIndex = 9999;

}  // namespace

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
        // A part index sizes the shape: a huge one once asked for gigabytes.
        if (index > kMaxPartIndex) {
          throw FormatError(path + ":" + std::to_string(p->GetLineNum()) + ": <part> index " +
                            std::to_string(index) + " beyond " + std::to_string(kMaxPartIndex));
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
  out << "<?xml version='1.0' encoding='ISO-8859-1'?>\n<dataset>\n<name>" << xml_escaped(name)
      << "</name>\n<images>\n";
  for (const auto& im : images) {
    out << "  <image file='" << xml_escaped(im.file) << "'>\n";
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

}  // namespace mien::shape
