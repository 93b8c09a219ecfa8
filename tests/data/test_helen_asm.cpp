// Real data: train on part of helen68/trainset, measure the error on faces the model did not see;
// the shipped model on the held-out part of the project's split.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "mien/core/image_io.hpp"
#include "mien/shape/detector.hpp"
#include "mien/shape/fit.hpp"
#include "mien/shape/landmarker.hpp"
#include "mien/shape/metrics.hpp"
#include "mien/shape/train.hpp"
#include "shipped.hpp"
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

// The shipped model (trained on the split's other 783 images) on the 87 held-out faces, from the
// detection that matches each (the 300-W protocol, as models/README.md measures it; a face not
// found counts as a failure): at least 97% found, the mean within the 0.040, the cascade's
// restarts worth their cost, and the rescue of boxes on part of the face harmless where the boxes
// hold whole faces (its gain is Landmarker.AStartBoxOnPartOfTheFaceIsRescuedByLargerStarts's).
TEST(HelenAsm, TheShippedModelOnTheHeldOutSplit) {
  const std::string root = mien::test::data_root();
  if (root.empty()) GTEST_SKIP() << "MIEN_DATA is unset: real-data test skipped";
  const std::vector<ListEntry> all = scan_image_dir(root + "/helen68/trainset");
  ASSERT_EQ(all.size(), 870u);
  const AsmModel& model = mien::test::shipped_model();
  FaceDetector detector(model.detector);
  LocateOptions with, once, unrescued;
  with.start = once.start = unrescued.start = StartBox::kMatchingDetection;
  once.fit.cascade_restarts = 0;
  unrescued.fit.rescue_above = 0.0;
  std::vector<double> errors, once_errors, unrescued_errors;
  int faces = 0, missed = 0;
  for (size_t i = 0; i < all.size(); i += 10) {
    ++faces;
    const Shape truth = *load_landmarks(all[i], 68);
    // Read and made grey as mien-asm-fit does (a JPEG decoded to grey directly differs a little).
    cv::Mat gray;
    cv::cvtColor(mien::read_image(all[i].image, cv::IMREAD_COLOR), gray, cv::COLOR_BGR2GRAY);
    for (auto [options, out] : {std::pair{&with, &errors}, std::pair{&once, &once_errors},
                                std::pair{&unrescued, &unrescued_errors}}) {
      const LocateResult r = locate_landmarks(model, detector, gray, *options, truth);
      if (!r.fit) {  // the detector's miss: the same for every option
        missed += options == &with;
        continue;
      }
      out->push_back(nme(r.fit->shape, truth, model.scheme, NmeNormalisation::kOuterCorners));
    }
  }
  ASSERT_EQ(faces, 87);
  const ErrorSummary s = summarise_errors(errors), s_once = summarise_errors(once_errors),
                     s_unrescued = summarise_errors(unrescued_errors);
  auto failures = [&](const std::vector<double>& e) {
    return missed + std::count_if(e.begin(), e.end(), [](double v) { return v > 0.08; });
  };
  std::cout << "shipped model, 87 held-out HELEN faces: " << missed << " not found; mean NME "
            << s.mean << " (median " << s.median << ", " << failures(errors)
            << " failures at 0.08 with the misses); the cascade once " << s_once.mean << " ("
            << failures(once_errors) << "); without the rescue " << s_unrescued.mean << " ("
            << failures(unrescued_errors) << ")\n";
  // Tolerances above the figures measured (1 not found; 0.0344 / 0.0316 / 1 failure, the miss;
  // once 0.0381 / 4; without the rescue 0.0344 / 1; 2026-12-24, the model with local stages and
  // the rescue once a face), for another machine's float rounding and OpenCV; the median at the
  // issue's aim itself.
  EXPECT_LE(missed, 2);  // 97% of 87 found
  EXPECT_LT(s.mean, 0.037);
  EXPECT_LE(s.median, 0.032);
  EXPECT_LE(failures(errors), 2);
  EXPECT_LT(s.mean, s_once.mean - 0.002);
  EXPECT_LT(failures(errors), failures(once_errors));
  // The rescue changes no face here since it runs once a face (2026-12-24; one, 0.0346 against
  // 0.0344, when every box's fit was rescued): within 0.001.
  EXPECT_LT(std::abs(s.mean - s_unrescued.mean), 0.001);
}
