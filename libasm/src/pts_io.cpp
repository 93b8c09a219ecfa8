// 300-W .pts files (docs/formats.md).
#include <cmath>
#include <iomanip>
#include <sstream>

#include "mien/core/atomic_file.hpp"
#include "mien/core/error.hpp"
#include "mien/core/text_lines.hpp"
#include "mien/shape/landmark_io.hpp"

namespace mien::shape {
namespace {

// 300-W files are 1-based (the top-left pixel centre is (1,1)); memory is 0-based. This constant
// is the one place the two conventions meet.
constexpr double kPtsOrigin = 1.0;
constexpr double kMaxPtsCoordinate = 1e6;

bool parse_xy(const std::string& line, double& x, double& y) {
  std::istringstream in(line);
  in.imbue(std::locale::classic());
  std::string rest;
  if (!(in >> x >> y)) return false;
  return !(in >> rest);
}

}  // namespace

Shape read_pts(const std::string& path, int expected_points) {
  std::vector<std::pair<double, double>> pts;
  int declared = -1;
  bool in_braces = false, saw_header = false, closed = false;
  for (const TextLine& line : read_text_lines(path, Comments::kKeep)) {
    const std::string& t = line.text;
    const int line_no = line.number;
    if (closed) throw_at_line(path, line_no, "text after the closing '}'");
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
        throw_at_line(path, line_no, "n_points is not a count: '" + t + "'");
      }
      continue;
    }
    if (t == "{") {
      if (in_braces || !pts.empty()) throw_at_line(path, line_no, "unexpected '{'");
      in_braces = true;
      continue;
    }
    if (t == "}") {
      if (!in_braces) throw_at_line(path, line_no, "'}' without '{'");
      in_braces = false;
      closed = true;
      continue;
    }
    if (saw_header && !in_braces) throw_at_line(path, line_no, "point outside '{ }'");
    double x = 0, y = 0;
    if (!parse_xy(t, x, y)) throw_at_line(path, line_no, "expected 'x y', got '" + t + "'");
    if (!std::isfinite(x) || !std::isfinite(y))
      throw_at_line(path, line_no, "coordinate is not finite");
    // No photo is a million pixels wide: larger values overflow the integer casts downstream.
    if (std::abs(x) > kMaxPtsCoordinate || std::abs(y) > kMaxPtsCoordinate)
      throw_at_line(path, line_no, "coordinate beyond +-1e6 px");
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

}  // namespace mien::shape
