// Training the cascade (Xiong and De la Torre 2013, section 3): perturbed starts around every
// training face, then stage by stage the features at the current estimates, the ridge regression
// of the true update on them, and every estimate moved by the learned stage.
#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "cascade_stage.hpp"
#include "mien/core/error.hpp"
#include "mien/core/image_io.hpp"
#include "mien/shape/train.hpp"

namespace mien::shape {
namespace {

struct Face {
  cv::Mat gray;
  Shape truth;
};

// Every readable image with landmarks, its flip with `mirror`, and their affine copies; the
// others are left out (the profile training reports them).
std::vector<Face> read_faces(const std::vector<ListEntry>& entries, const Scheme& scheme,
                             bool mirror, const CascadeOptions& options, int threads) {
  std::vector<std::vector<Face>> per(entries.size());
  parallel_for(int(entries.size()), threads, [&](int i) {
    try {
      const auto truth = load_landmarks(entries[i], scheme.n_points);
      if (!truth) return;
      Face f{read_image(entries[i].image, cv::IMREAD_GRAYSCALE), *truth};
      if (mirror) {
        Face m;
        cv::flip(f.gray, m.gray, 1);
        m.truth = mirror_shape(f.truth, scheme, f.gray.cols);
        per[i].push_back(std::move(m));
      }
      per[i].insert(per[i].begin(), std::move(f));
      const size_t originals = per[i].size();
      for (size_t k = 0; k < originals; ++k) {
        for (int a = 0; a < options.affine_copies; ++a) {
          // Each copy's generator seeded by its own number: the copies do not depend on threads.
          const unsigned copy = unsigned((i * 2 + k) * options.affine_copies + a);
          AffineCopy c = affine_copy(per[i][k].gray, per[i][k].truth, options.affine_jitter,
                                     options.seed * 7919u + copy);
          per[i].push_back({std::move(c.gray), std::move(c.truth)});
        }
      }
    } catch (const std::exception&) {
    }
  });
  std::vector<Face> faces;
  for (auto& p : per)
    for (auto& f : p) faces.push_back(std::move(f));
  return faces;
}

// The model's mean shape placed on the truth by scale and translation (where a detector box
// would put it), then moved by a random similarity: a start as the fit sees them.
Shape perturbed_start(const AsmModel& model, const Shape& truth, const CascadeOptions& o,
                      std::mt19937& rng) {
  const Shape mean = model.shape_model.mean_shape();
  const double scale = truth.rms_radius() / mean.rms_radius();
  const Eigen::RowVector2d c = truth.centroid();
  std::normal_distribution<double> g(0.0, 1.0);
  const double width = truth.bounding_box().width;
  const Similarity jitter = Similarity::from_scale_rotation(
      scale * std::exp(o.jitter_scale * g(rng)), o.jitter_roll * g(rng),
      c.x() + o.jitter_shift * width * g(rng), c.y() + o.jitter_shift * width * g(rng));
  return jitter.apply(mean);
}

// Row blocks of X whose X^T X are summed in this order whatever the number of threads, so that a
// model does not depend on it.
constexpr int kGramBlocks = 4;

// The ridge solution W of min |X W - Y|^2 + lambda |W without its bias row|^2, lambda =
// `regularisation` times the mean diagonal of X^T X (the features' mean square). X^T X (most of
// the time: 5e11 multiply-adds for 4 x 4 grids) is summed from row blocks on `threads`.
Eigen::MatrixXf ridge(const Eigen::MatrixXf& x, const Eigen::MatrixXf& y, double regularisation,
                      int threads) {
  const int d = int(x.cols()), rows = int(x.rows());
  std::vector<Eigen::MatrixXd> gram(kGramBlocks);
  parallel_for(kGramBlocks, threads, [&](int k) {
    const int begin = int(std::int64_t(rows) * k / kGramBlocks);
    const int end = int(std::int64_t(rows) * (k + 1) / kGramBlocks);
    const Eigen::MatrixXd block = x.middleRows(begin, end - begin).cast<double>();
    gram[k] = Eigen::MatrixXd::Zero(d, d);
    gram[k].selfadjointView<Eigen::Lower>().rankUpdate(block.transpose());
  });
  Eigen::MatrixXd a = std::move(gram[0]);
  for (int k = 1; k < kGramBlocks; ++k) {
    a.triangularView<Eigen::Lower>() += gram[k];
    gram[k] = Eigen::MatrixXd();
  }
  const int features = d - 1;
  const double lambda = regularisation * a.diagonal().head(features).mean();
  a.diagonal().head(features).array() += lambda;
  const Eigen::MatrixXd rhs = x.cast<double>().transpose() * y.cast<double>();
  return a.selfadjointView<Eigen::Lower>().llt().solve(rhs).cast<float>();
}

// A local stage's maps: for each point, the ridge regression of its own residual (working frame)
// on the features of the points within `reach` of it (local_features) and the bias.
Eigen::MatrixXf local_maps(const std::vector<Face>& faces,
                           const std::vector<detail::StageInput>& inputs, int starts, int grid,
                           int reach, double regularisation, int threads) {
  const int n = int(inputs.size()), points = inputs.front().working.size();
  const int per_point = cascade_point_features(grid);
  const int d = (2 * reach + 1) * per_point + 1;
  Eigen::MatrixXf maps(d, 2 * points);
  parallel_for(points, threads, [&](int p) {
    Eigen::MatrixXf xp(n, d), yp(n, 2);
    Eigen::VectorXf row;
    for (int i = 0; i < n; ++i) {
      detail::local_features(inputs[i].features, p, points, per_point, reach, row);
      xp.row(i) = row.transpose();
      const Shape truth = inputs[i].to_frame.apply(faces[i / starts].truth);
      yp(i, 0) = float(truth.x(p) - inputs[i].working.x(p));
      yp(i, 1) = float(truth.y(p) - inputs[i].working.y(p));
    }
    maps.middleCols<2>(2 * p) = ridge(xp, yp, regularisation, 1);
  });
  return maps;
}

}  // namespace

Cascade train_cascade(const std::vector<ListEntry>& entries, const AsmModel& model,
                      const CascadeOptions& options, bool mirror, int threads,
                      const ProgressFn& progress) {
  options.validate();
  threads = resolve_threads(threads);
  const std::vector<Face> faces = read_faces(entries, model.scheme, mirror, options, threads);
  if (faces.size() < 2) throw InvalidArgument("train_cascade: fewer than 2 readable faces");
  Cascade cascade;
  cascade.options = options;
  cascade.basis = detail::update_basis(model.shape_model);
  const int q = int(cascade.basis.cols());
  const int n = int(faces.size()) * options.starts;
  std::vector<Shape> estimates(n);
  for (int i = 0; i < n; ++i) {
    // One generator per start, seeded by its number: the starts do not depend on the threads.
    std::mt19937 rng(options.seed * 1000003u + unsigned(i));
    estimates[i] = perturbed_start(model, faces[i / options.starts].truth, options, rng);
  }
  // Where each start's run made its source last (its start, or the estimate of the stage that
  // made it again): the source is made again from it for each stage, the same pixels as
  // run_cascade's, without keeping one per start.
  std::vector<Shape> source_made_at = estimates;
  for (int s = 0; s < options.stages; ++s) {
    const int cell = options.cell(s), grid = options.grid_of(s);
    // A local stage reads its points' features from the inputs: no global design matrix.
    const bool local = s >= options.stages - options.local_stages;
    const int d = model.n_points() * cascade_point_features(grid) + 1;
    Eigen::MatrixXf x(local ? 0 : n, d), y(local ? 0 : n, q);
    std::vector<detail::StageInput> inputs(n);
    const std::string stage = "train: cascade stage " + std::to_string(s + 1);
    parallel_for_progress(n, threads, stage, progress, [&](int i, int) {
      const Face& f = faces[i / options.starts];
      FrameSource source =
          detail::run_source(model, options.face_rms_px, f.gray, source_made_at[i]);
      bool remade = false;
      inputs[i] = detail::stage_input(model, options.face_rms_px, f.gray, estimates[i], cell, grid,
                                      source, &remade);
      if (remade) source_made_at[i] = estimates[i];
      if (local) return;
      x.row(i) = inputs[i].features.transpose();
      const Eigen::VectorXf target =
          (inputs[i].to_frame.apply(f.truth).as_vector() - inputs[i].working.as_vector())
              .cast<float>();
      y.row(i) = (cascade.basis.transpose() * target).transpose();
    });
    CascadeStage st;
    st.cell = cell;
    st.grid = grid;
    st.local = local;
    if (st.local) {
      st.reach = options.local_reach;
      st.map = local_maps(faces, inputs, options.starts, grid, st.reach, options.regularisation,
                          threads);
    } else {
      st.map = ridge(x, y, options.regularisation, threads);
    }
    parallel_for(n, threads, [&](int i) {
      estimates[i] = detail::apply_stage(model, cascade.basis, st, inputs[i], options.face_rms_px);
    });
    cascade.stages.push_back(std::move(st));
  }
  return cascade;
}

}  // namespace mien::shape
