#include "mien/fap/foreshortening.hpp"

#include <algorithm>
#include <cmath>
#include <set>

namespace mien::fap {
namespace {

// A span between two point sets that mirror each other, and the scheme's midline points at its
// height.
struct Span {
  std::vector<int> from, to, midline;
  double reference_y = 0;
};

double mean_x(const shape::Shape& s, const std::vector<int>& idx) {
  double m = 0;
  for (int i : idx) m += s.x(i);
  return m / double(idx.size());
}

double mean_y(const shape::Shape& s, const std::vector<int>& idx) {
  double m = 0;
  for (int i : idx) m += s.y(i);
  return m / double(idx.size());
}

bool mirrors(const shape::Scheme& scheme, const std::vector<int>& a, const std::vector<int>& b) {
  if (int(scheme.mirror.size()) != scheme.n_points || a.empty()) return false;
  std::set<int> image, other(b.begin(), b.end());
  for (int i : a) image.insert(scheme.mirror[i]);
  return image == other;
}

std::vector<Span> mirrored_spans(const shape::Scheme& scheme, const shape::Shape& reference) {
  std::vector<Span> spans;
  for (const auto& d : scheme.fapu) {
    if (d.axis == "y" || !mirrors(scheme, d.from, d.to)) continue;
    Span s{d.from, d.to, {}, 0.5 * (mean_y(reference, d.from) + mean_y(reference, d.to))};
    // The midline at the span's height: within a third of its length above or below it.
    const double reach = std::abs(mean_x(reference, d.to) - mean_x(reference, d.from)) / 3.0;
    for (int k = 0; k < scheme.n_points; ++k)
      if (scheme.mirror[k] == k && std::abs(reference.y(k) - s.reference_y) <= reach)
        s.midline.push_back(k);
    if (!s.midline.empty()) spans.push_back(s);
  }
  return spans;
}

}  // namespace

std::vector<double> side_foreshortening(const shape::Scheme& scheme, const shape::Shape& face,
                                        const shape::Shape& reference) {
  std::vector<double> factor(size_t(scheme.n_points), 1.0);
  const std::vector<Span> spans = mirrored_spans(scheme, reference);
  if (spans.empty() || face.size() != scheme.n_points || reference.size() != scheme.n_points)
    return factor;
  for (int k = 0; k < scheme.n_points; ++k) {
    if (scheme.mirror[k] == k) continue;  // on the midline: no side
    const Span* span = &spans.front();
    for (const auto& s : spans)
      if (std::abs(reference.y(k) - s.reference_y) < std::abs(reference.y(k) - span->reference_y))
        span = &s;
    const double centre = mean_x(face, span->midline);
    const double a = std::abs(mean_x(face, span->from) - centre);
    const double b = std::abs(mean_x(face, span->to) - centre);
    if (!(a + b > 0)) continue;
    // The point's side: the end of the span on the same side of the midline.
    const bool from_side = (face.x(k) - centre) * (mean_x(face, span->from) - centre) > 0;
    const double half = from_side ? a : b;
    const double relative = half / (0.5 * (a + b)) - 1.0;
    const double turn =
        std::copysign(std::max(0.0, std::abs(relative) - kFrontalAsymmetry), relative);
    const double side = std::clamp(1.0 + turn, kMinSideFactor, kMaxSideFactor);
    const double t = half > 0 ? std::min(1.0, std::abs(face.x(k) - centre) / half) : 1.0;
    factor[size_t(k)] = 1.0 + (side - 1.0) * t;
  }
  return factor;
}

}  // namespace mien::fap
