// The face mesh (section 2.2.1 of the paper): a Delaunay triangulation of the neutral landmarks
// plus anchor points on the image border, so that the face moves and the rest of the image stays.
// The same triangle list serves the expression shape.
// Thread-safety: pure functions and value types; safe from any number of threads.
#pragma once

#include <array>
#include <opencv2/core/types.hpp>
#include <vector>

#include "mien/shape/shape.hpp"

namespace mien::fap {

struct MeshOptions {
  int anchors_per_side = 4;  // border segments per image side (corners included)
  void validate() const;
};

struct Mesh {
  int n_landmarks = 0;                        // vertices [0, n_landmarks) are the landmarks
  std::vector<cv::Point2d> vertices;          // landmarks, then the border anchors
  std::vector<std::array<int, 3>> triangles;  // counter-clockwise on screen on the topology
};

// Triangulates the landmarks with cv::Subdiv2D; the vertices sit at `neutral` (image
// coordinates). The triangle list is the Delaunay triangulation of `topology` when given (the
// paper triangulates the expression shape S_i: its open mouth then has triangles across the
// opening, not across the closed lips), of `neutral` otherwise. Landmarks outside the image are
// kept (the border anchors then sit on the box of image and landmarks). Throws InvalidArgument for
// a too small image, non-finite landmarks or a topology of another size.
Mesh build_mesh(const shape::Shape& neutral, cv::Size image, const MeshOptions& options = {},
                const shape::Shape* topology = nullptr);

// The vertices of `mesh` with the landmarks replaced by `moved` (the anchors stay).
std::vector<cv::Point2d> moved_vertices(const Mesh& mesh, const shape::Shape& moved);

// Twice the signed area of a triangle, positive for counter-clockwise on screen (eq 10).
double signed_area2(const cv::Point2d& a, const cv::Point2d& b, const cv::Point2d& c);

// The triangles whose orientation flips (or which collapse) between the mesh and `to`, leaving out
// those flagged in `ignore` (one flag per triangle) when given.
std::vector<int> folded_triangles(const Mesh& mesh, const std::vector<cv::Point2d>& to,
                                  const std::vector<char>* ignore = nullptr);

// The largest t in [0, 1] for which mesh.vertices + t (to - mesh.vertices) folds no triangle not
// ignored (bisection to 1e-3); 1 when `to` itself folds nothing.
double largest_unfolded_step(const Mesh& mesh, const std::vector<cv::Point2d>& to,
                             const std::vector<char>* ignore = nullptr);

// Per vertex, the fraction of its move (mesh.vertices -> to) that it may make so that no triangle
// folds, as large as may be: only the vertices of triangles that would fold are held back (each
// step shortens their moves by 5%), their neighbours taper towards them (a point makes at most
// 0.25 more of its move than any neighbour), the rest move in full. Triangles already degenerate at
// rest, or flagged in `ignore`, are left out. All fractions 1 when `to` folds nothing.
std::vector<double> local_move_fractions(const Mesh& mesh, const std::vector<cv::Point2d>& to,
                                         const std::vector<char>* ignore = nullptr);

// The triangles whose three vertices are all landmarks (not border anchors): the face itself.
std::vector<std::array<int, 3>> landmark_triangles(const Mesh& mesh);

// Flags the triangles whose three vertices all belong to `points` (e.g. the inner lips).
std::vector<char> triangles_within(const Mesh& mesh, const std::vector<int>& points);

}  // namespace mien::fap
