// Real data: train on part of helen68/trainset, measure the error on faces the model did not see.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "mien/shape/fit.hpp"
#include "mien/shape/metrics.hpp"
#include "mien/shape/train.hpp"
#include "synthetic.hpp"

using namespace mien::shape;

TEST(HelenAsm, HeldOutErrorFromTheTrueBox) {
  const std::string root = mien::test::data_root();
  if (root.empty()) GTEST_SKIP() << "MIEN_DATA is unset: real-data test skipped";
  std::vector<ListEntry> all = scan_image_dir(root + "/helen68/trainset");
  ASSERT_GE(all.size(), 300u);
  // The project's fixed split (scripts/split_helen.sh): every 10th image is a test image.
  std::vector<ListEntry> train_set, test_set;
  for (size_t i = 0; i < all.size(); ++i) (i % 10 == 0 ? test_set : train_set).push_back(all[i]);
  train_set.resize(250);
  test_set.resize(40);
  TrainOptions o;
  o.learn_detector_box = false;
  const TrainResult r = train(train_set, find_scheme("ibug68"), o);
  EXPECT_EQ(r.report.n_used, 250);
  EXPECT_GE(r.model.shape_model.variance_explained(), 0.98);
  std::vector<double> start_errors, fit_errors;
  for (const auto& e : test_set) {
    const Shape truth = *load_landmarks(e, 68);
    const cv::Mat gray = cv::imread(e.image, cv::IMREAD_GRAYSCALE);
    const Shape start = initial_shape(r.model, points_box(truth), BoxSource::kPoints);
    start_errors.push_back(nme(start, truth, r.model.scheme, NmeNormalisation::kOuterCorners));
    fit_errors.push_back(nme(fit(r.model, gray, start).shape, truth, r.model.scheme,
                             NmeNormalisation::kOuterCorners));
  }
  const ErrorSummary s0 = summarise_errors(start_errors), s1 = summarise_errors(fit_errors);
  std::cout << "HELEN held-out (250 train, 40 test, true box): start NME " << s0.mean
            << ", fitted NME " << s1.mean << " (median " << s1.median << ")\n";
  // The search must clearly improve on its start.
  EXPECT_LT(s1.mean, 0.07);  // the target; measured 0.053 (2026-12-14)
  EXPECT_LT(s1.mean, 0.75 * s0.mean);
}
