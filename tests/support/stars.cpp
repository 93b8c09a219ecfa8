#include "stars.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "synthetic.hpp"

namespace mien::test {

using namespace mien::shape;

Shape star(double cx, double cy, double r, double aspect, double angle) {
  Shape s(kStarPoints);
  for (int i = 0; i < kStarPoints; ++i) {
    const double t = 2.0 * M_PI * i / kStarPoints + angle;
    const double rr = (i % 2 == 0) ? r : 0.6 * r;
    s.set(i, cx + rr * aspect * std::sin(t), cy - rr * std::cos(t));
  }
  return s;
}

cv::Mat draw_star(const Shape& s) {
  cv::Mat img(220, 240, CV_8UC1, cv::Scalar(40));
  std::vector<cv::Point> poly;
  for (int i = 0; i < s.size(); ++i)
    poly.emplace_back(int(std::lround(s.x(i) * 16)), int(std::lround(s.y(i) * 16)));
  cv::fillPoly(img, std::vector<std::vector<cv::Point>>{poly}, cv::Scalar(200), cv::LINE_AA, 4);
  cv::GaussianBlur(img, img, cv::Size(0, 0), 1.0);
  cv::Mat noise(img.size(), CV_8SC1);
  cv::randn(noise, 0, 4);
  cv::Mat out;
  cv::add(img, noise, out, cv::noArray(), CV_8U);
  return out;
}

StarSet make_star_set(const std::string& name, int count, unsigned seed) {
  StarSet set;
  set.dir = temp_dir(name);
  std::mt19937 rng(seed);
  cv::theRNG().state = seed;
  std::uniform_real_distribution<double> c(-12, 12), r(55, 70), a(0.85, 1.15), ang(-0.12, 0.12);
  for (int i = 0; i < count; ++i) {
    const Shape s = star(120 + c(rng), 110 + c(rng), r(rng), a(rng), ang(rng));
    const std::string img = set.dir + "/star" + std::to_string(i) + ".png";
    cv::imwrite(img, draw_star(s));
    write_pts(set.dir + "/star" + std::to_string(i) + ".pts", s);
    set.entries.push_back({img, "", std::nullopt, ""});
    set.truths.push_back(s);
  }
  return set;
}

TrainOptions star_options(DescriptorKind kind) {
  TrainOptions o;
  o.learn_detector_box = false;
  o.profile.kind = kind;
  o.profile.face_rms_px = 30;
  o.profile.levels = 2;
  o.profile.search_half_length = kind == DescriptorKind::kNormal ? 5 : 3;
  o.profile.half_length = kind == DescriptorKind::kHog ? 8 : 4;  // hog: 4x4 cells of 4 px
  o.shape.variance_kept = 0.99;
  o.threads = 2;
  return o;
}

}  // namespace mien::test
