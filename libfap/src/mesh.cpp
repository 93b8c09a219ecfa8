#include "mien/fap/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/imgproc.hpp>
#include <set>

#include "mien/core/error.hpp"

namespace mien::fap {
namespace {

// A triangle whose doubled area falls below this (px^2) counts as collapsed.
constexpr double kMinArea2 = 1e-6;
// A neutral triangle thinner than this (px, its smallest height) holds no texture to mirror: the
// lips of a closed mouth meet in such slivers, and the order of their points is noise. 2 px since
// 2026-12-24 (1 before): the corners of closed lips, fitted or hand-placed, leave slivers 1-2 px
// thick that a wide opening flips, and the fold limit then held the whole mouth back (13 of 258
// syntheses of the HELEN test photos fold-limited at 1 px, 3 at 2; docs/design-notes.md).
constexpr double kSliverThickness = 2.0;

}  // namespace

void MeshOptions::validate() const {
  if (anchors_per_side < 1) {
    throw InvalidArgument("MeshOptions: anchors_per_side " + std::to_string(anchors_per_side) +
                          " < 1");
  }
}

double signed_area2(const cv::Point2d& a, const cv::Point2d& b, const cv::Point2d& c) {
  // With y pointing down, a screen-counter-clockwise triangle has a negative math-convention
  // cross product: negate so that it is positive.
  return -((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
}

namespace {

double thickness(const cv::Point2d& a, const cv::Point2d& b, const cv::Point2d& c) {
  const double longest = std::max({cv::norm(b - a), cv::norm(c - b), cv::norm(a - c)});
  return longest > 0 ? std::abs(signed_area2(a, b, c)) / longest : 0.0;
}

}  // namespace

Mesh build_mesh(const shape::Shape& neutral, cv::Size image, const MeshOptions& options,
                const shape::Shape* topology) {
  options.validate();
  if (topology && (topology->size() != neutral.size() || !topology->all_finite()))
    throw InvalidArgument("build_mesh: the topology shape differs in size or is not finite");
  if (image.width < 2 || image.height < 2)
    throw InvalidArgument("build_mesh: image size " + std::to_string(image.width) + "x" +
                          std::to_string(image.height) + " is too small");
  if (!neutral.all_finite()) throw InvalidArgument("build_mesh: non-finite landmarks");
  Mesh mesh;
  mesh.n_landmarks = neutral.size();
  for (int i = 0; i < neutral.size(); ++i) mesh.vertices.push_back(neutral.point(i));
  // The border box: the image, grown to hold every landmark.
  cv::Rect2d lm = neutral.bounding_box();
  if (topology) lm |= topology->bounding_box();
  const double x0 = std::min(0.0, std::floor(lm.x) - 1), y0 = std::min(0.0, std::floor(lm.y) - 1);
  const double x1 = std::max(double(image.width - 1), std::ceil(lm.x + lm.width) + 1);
  const double y1 = std::max(double(image.height - 1), std::ceil(lm.y + lm.height) + 1);
  const int k = options.anchors_per_side;
  for (int i = 0; i < k; ++i) {
    const double f = double(i) / k;
    mesh.vertices.push_back({x0 + f * (x1 - x0), y0});
    mesh.vertices.push_back({x1, y0 + f * (y1 - y0)});
    mesh.vertices.push_back({x1 - f * (x1 - x0), y1});
    mesh.vertices.push_back({x0, y1 - f * (y1 - y0)});
  }
  cv::Subdiv2D subdiv(cv::Rect(int(x0) - 1, int(y0) - 1, int(x1 - x0) + 3, int(y1 - y0) + 3));
  // getTriangleList gives coordinates: map them back to vertex indices (a duplicate point keeps
  // its first vertex). Triangles through Subdiv2D's virtual outer vertices fall outside the rect
  // and are not listed.
  std::vector<cv::Point2d> where = mesh.vertices;
  if (topology)
    for (int i = 0; i < topology->size(); ++i) where[i] = topology->point(i);
  std::map<std::pair<float, float>, int> vertex_at;
  for (size_t v = 0; v < where.size(); ++v) {
    const cv::Point2f p(float(where[v].x), float(where[v].y));
    subdiv.insert(p);
    vertex_at.emplace(std::make_pair(p.x, p.y), int(v));
  }
  std::vector<cv::Vec6f> list;
  subdiv.getTriangleList(list);
  std::set<std::array<int, 3>> seen;
  for (const auto& t : list) {
    std::array<int, 3> tri{};
    bool ok = true;
    for (int j = 0; j < 3; ++j) {
      const auto it = vertex_at.find({t[2 * j], t[2 * j + 1]});
      if (it == vertex_at.end()) {
        ok = false;
        break;
      }
      tri[j] = it->second;
    }
    if (!ok) continue;
    const auto& v = where;
    const double a = signed_area2(v[tri[0]], v[tri[1]], v[tri[2]]);
    if (std::abs(a) < kMinArea2) continue;
    if (a < 0) std::swap(tri[1], tri[2]);
    std::rotate(tri.begin(), std::min_element(tri.begin(), tri.end()), tri.end());
    if (seen.insert(tri).second) mesh.triangles.push_back(tri);
  }
  return mesh;
}

std::vector<cv::Point2d> moved_vertices(const Mesh& mesh, const shape::Shape& moved) {
  if (moved.size() != mesh.n_landmarks) {
    throw InvalidArgument("moved_vertices: " + std::to_string(moved.size()) +
                          " landmarks for a mesh of " + std::to_string(mesh.n_landmarks));
  }
  std::vector<cv::Point2d> v = mesh.vertices;
  for (int i = 0; i < moved.size(); ++i) v[i] = moved.point(i);
  return v;
}

std::vector<int> folded_triangles(const Mesh& mesh, const std::vector<cv::Point2d>& to,
                                  const std::vector<char>* ignore) {
  // The triangles are oriented on the topology shape: a fold is an orientation that differs
  // between the two ends of the move.
  std::vector<int> out;
  const auto& from = mesh.vertices;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (ignore && (*ignore)[t]) continue;
    const auto& tri = mesh.triangles[t];
    const double a = signed_area2(from[tri[0]], from[tri[1]], from[tri[2]]);
    const double b = signed_area2(to[tri[0]], to[tri[1]], to[tri[2]]);
    const bool flipped =
        a * b < 0 && thickness(from[tri[0]], from[tri[1]], from[tri[2]]) >= kSliverThickness;
    if (flipped || std::abs(b) < kMinArea2) out.push_back(int(t));
  }
  return out;
}

std::vector<char> triangles_within(const Mesh& mesh, const std::vector<int>& points) {
  std::vector<char> in(mesh.vertices.size(), 0), out;
  for (int p : points)
    if (p >= 0 && p < int(in.size())) in[p] = 1;
  for (const auto& tri : mesh.triangles) out.push_back(in[tri[0]] && in[tri[1]] && in[tri[2]]);
  return out;
}

double largest_unfolded_step(const Mesh& mesh, const std::vector<cv::Point2d>& to,
                             const std::vector<char>* ignore) {
  auto at = [&](double t) {
    std::vector<cv::Point2d> v(to.size());
    for (size_t i = 0; i < to.size(); ++i) v[i] = mesh.vertices[i] + t * (to[i] - mesh.vertices[i]);
    return v;
  };
  if (folded_triangles(mesh, to, ignore).empty()) return 1.0;
  double lo = 0.0, hi = 1.0;
  while (hi - lo > 1e-3) {
    const double mid = 0.5 * (lo + hi);
    (folded_triangles(mesh, at(mid), ignore).empty() ? lo : hi) = mid;
  }
  return lo;
}

namespace {

// Caps every fraction at its mesh neighbours' plus `slope`, so that a held-back point's
// neighbourhood tapers towards it instead of meeting it at a kink.
void taper(const Mesh& mesh, double slope, std::vector<double>& fraction) {
  for (bool changed = true; changed;) {
    changed = false;
    for (const auto& tri : mesh.triangles)
      for (int a : tri)
        for (int b : tri)
          if (fraction[a] > fraction[b] + slope + 1e-12) {
            fraction[a] = fraction[b] + slope;
            changed = true;
          }
  }
}

// Neighbours of every vertex through the triangles.
std::vector<std::vector<int>> neighbours(const Mesh& mesh) {
  std::vector<std::vector<int>> out(mesh.vertices.size());
  for (const auto& tri : mesh.triangles)
    for (int a : tri)
      for (int b : tri)
        if (a != b && std::find(out[a].begin(), out[a].end(), b) == out[a].end())
          out[a].push_back(b);
  return out;
}

// Gives every held-back point back as much of its move as it can take without a fold (and
// within the taper), one point at a time by bisection: the shrinking overshoots.
void grow_back(const Mesh& mesh, const std::vector<cv::Point2d>& to, const std::vector<char>& skip,
               double slope, std::vector<double>& fraction, std::vector<cv::Point2d>& at) {
  const auto nb = neighbours(mesh);
  auto place = [&](size_t i, double f) {
    at[i] = mesh.vertices[i] + f * (to[i] - mesh.vertices[i]);
  };
  for (int pass = 0; pass < 2; ++pass) {
    for (size_t i = 0; i < to.size(); ++i) {
      if (fraction[i] >= 1.0) continue;
      double hi = 1.0;
      for (int j : nb[i]) hi = std::min(hi, fraction[j] + slope);
      double lo = fraction[i];
      for (int k = 0; k < 10 && hi > lo + 1e-3; ++k) {
        const double mid = 0.5 * (lo + hi);
        place(i, mid);
        (folded_triangles(mesh, at, &skip).empty() ? lo : hi) = mid;
      }
      fraction[i] = lo;
      place(i, lo);
    }
  }
}

}  // namespace

std::vector<double> local_move_fractions(const Mesh& mesh, const std::vector<cv::Point2d>& to,
                                         const std::vector<char>* ignore) {
  // Shortening by kShrink per step, kMaxSteps steps reach 0.95^300 < 1e-6: the rest position,
  // which folds nothing once its own degenerate triangles are left out. kSlope: how much more of
  // its move a point may make than its neighbour (the taper around a held-back point; at 0.25 a
  // fold at the lips held most of a face back).
  constexpr double kShrink = 0.95;
  constexpr int kMaxSteps = 300;
  constexpr double kSlope = 0.5;
  std::vector<char> skip = ignore ? *ignore : std::vector<char>(mesh.triangles.size(), 0);
  for (int t : folded_triangles(mesh, mesh.vertices, nullptr)) skip[t] = 1;
  std::vector<double> fraction(to.size(), 1.0);
  std::vector<cv::Point2d> at = to;
  for (int step = 0; step < kMaxSteps; ++step) {
    const std::vector<int> folded = folded_triangles(mesh, at, &skip);
    if (folded.empty()) break;
    for (int t : folded)
      for (int v : mesh.triangles[t]) fraction[v] *= kShrink;
    taper(mesh, kSlope, fraction);
    for (size_t i = 0; i < to.size(); ++i)
      at[i] = mesh.vertices[i] + fraction[i] * (to[i] - mesh.vertices[i]);
  }
  if (folded_triangles(mesh, at, &skip).empty()) grow_back(mesh, to, skip, kSlope, fraction, at);
  return fraction;
}

std::vector<std::array<int, 3>> landmark_triangles(const Mesh& mesh) {
  std::vector<std::array<int, 3>> out;
  for (const auto& t : mesh.triangles)
    if (t[0] < mesh.n_landmarks && t[1] < mesh.n_landmarks && t[2] < mesh.n_landmarks)
      out.push_back(t);
  return out;
}

}  // namespace mien::fap
