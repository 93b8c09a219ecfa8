#include <Eigen/Core>
// after Eigen
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>

#include "mien/core/atomic_file.hpp"
#include "mien/core/error.hpp"
#include "mien/core/yaml_file.hpp"
#include "mien/shape/asm_model.hpp"

namespace mien::shape {
namespace {

constexpr const char* kFormat = "mien.asm_model";

using Reader = YamlReader;

void write_mapping(cv::FileStorage& fs, const std::string& key, const BoxMapping& m) {
  fs << key << "{"
     << "n_samples" << m.n_samples << "rms_error" << m.rms_error;
  write_matrix(fs, "mean_in_box", m.mean_in_box.points());
  fs << "}";
}

BoxMapping read_mapping(const Reader& r, const std::string& key, int n) {
  BoxMapping m;
  m.n_samples = r.integer(key + ".n_samples");
  m.rms_error = r.real(key + ".rms_error");
  m.mean_in_box = Shape(Points(r.matrix(key + ".mean_in_box", n, 2)));
  return m;
}

// The profiles' options, validated: a bad value is the file's fault.
ProfileOptions read_profile_options(const cv::FileStorage& in, const Reader& r,
                                    const std::string& path) {
  ProfileOptions po;
  try {
    po.kind = descriptor_kind_from_string(r.str("profiles.kind"));
  } catch (const InvalidArgument& e) {
    throw FormatError(path + ": key 'profiles.kind': " + e.what());
  }
  po.levels = r.integer("profiles.levels");
  po.half_length = r.integer("profiles.half_length");
  po.search_half_length = r.integer("profiles.search_half_length");
  po.face_rms_px = r.real("profiles.face_rms_px");
  // Added without a version change: files written before it searched unrotated.
  po.upright = !in.root()["profiles"]["upright"].empty() && r.integer("profiles.upright") != 0;
  po.regularisation = r.real("profiles.regularisation");
  try {
    po.validate();
  } catch (const InvalidArgument& e) {
    throw FormatError(path + ": key 'profiles': " + e.what());
  }
  return po;
}

// The cascade (cascade.hpp), when the model has one.
void write_cascade(cv::FileStorage& fs, const Cascade& c) {
  const CascadeOptions& o = c.options;
  fs << "cascade"
     << "{"
     << "face_rms_px" << o.face_rms_px << "starts" << o.starts << "jitter_shift" << o.jitter_shift
     << "jitter_scale" << o.jitter_scale << "jitter_roll" << o.jitter_roll << "regularisation"
     << o.regularisation << "seed" << int(o.seed);
  // Written only when used, so that models trained without them keep their bytes.
  if (o.affine_copies > 0)
    fs << "affine_copies" << o.affine_copies << "affine_jitter" << o.affine_jitter;
  write_matrix(fs, "basis", c.basis.cast<double>(), true);
  fs << "stages"
     << "[";
  for (const CascadeStage& st : c.stages) {
    fs << "{"
       << "cell" << st.cell << "grid" << st.grid;
    if (st.local) fs << "local" << 1 << "reach" << st.reach;  // older models keep their bytes
    write_matrix(fs, "map", st.map.cast<double>(), true);
    fs << "}";
  }
  fs << "]"
     << "}";
}

Cascade read_cascade(const cv::FileStorage& in, const Reader& r, const std::string& path, int n) {
  Cascade c;
  if (in.root()["cascade"].empty()) return c;
  CascadeOptions& o = c.options;
  if (!in.root()["cascade"]["face_rms_px"].empty()) o.face_rms_px = r.real("cascade.face_rms_px");
  o.starts = r.integer("cascade.starts");
  o.jitter_shift = r.real("cascade.jitter_shift");
  o.jitter_scale = r.real("cascade.jitter_scale");
  o.jitter_roll = r.real("cascade.jitter_roll");
  o.regularisation = r.real("cascade.regularisation");
  o.seed = unsigned(r.integer("cascade.seed"));
  if (!in.root()["cascade"]["affine_copies"].empty()) {  // absent before 2026-12-22: none
    o.affine_copies = r.integer("cascade.affine_copies");
    o.affine_jitter = r.real("cascade.affine_jitter");
  }
  c.basis = r.matrix("cascade.basis", 2 * n, -1).cast<float>();
  if (c.basis.cols() > 2 * n)
    throw FormatError(path + ": key 'cascade.basis' has too many columns");
  const cv::FileNode stages = r.node("cascade.stages");
  if (!stages.isSeq() || stages.size() < 1 || stages.size() > 10)
    throw FormatError(path + ": key 'cascade.stages' must hold 1 to 10 stages");
  o.cell_px.clear();
  o.grid.clear();
  for (int s = 0; s < int(stages.size()); ++s) {
    const Reader sr(stages[s], path);
    CascadeStage st;
    st.cell = sr.integer("cell");
    // Models before 2026-12-17 state no grid: theirs is 2 x 2.
    st.grid = stages[s]["grid"].empty() ? kCascadeCells : sr.integer("grid");
    if (st.grid < 1 || st.grid > 6) {
      throw FormatError(path + ": key 'grid' out of range: " + std::to_string(st.grid) +
                        " (1..6; in cascade.stages[" + std::to_string(s) + "])");
    }
    st.local = !stages[s]["local"].empty() && sr.integer("local") != 0;
    if (st.local) {
      st.reach = sr.integer("reach");
      if (st.reach < 0 || st.reach > 8) {
        throw FormatError(path + ": key 'reach' out of range: " + std::to_string(st.reach) +
                          " (0..8; in cascade.stages[" + std::to_string(s) + "])");
      }
    }
    try {
      st.map =
          st.local
              ? sr.matrix("map", (2 * st.reach + 1) * cascade_point_features(st.grid) + 1, 2 * n)
                    .cast<float>()
              : sr.matrix("map", n * cascade_point_features(st.grid) + 1, int(c.basis.cols()))
                    .cast<float>();
    } catch (const FormatError& e) {
      throw FormatError(std::string(e.what()) + " (in cascade.stages[" + std::to_string(s) + "])");
    }
    o.cell_px.push_back(st.cell);
    o.grid.push_back(st.grid);
    c.stages.push_back(std::move(st));
  }
  o.stages = int(c.stages.size());
  // The local stages are the last ones.
  for (int s = 0; s < o.stages; ++s) {
    if (c.stages[s].local) {
      ++o.local_stages;
      o.local_reach = c.stages[s].reach;
    } else if (o.local_stages > 0) {
      throw FormatError(path + ": key 'cascade.stages': a global stage after a local one (stage " +
                        std::to_string(s) + ")");
    }
  }
  try {
    o.validate();
  } catch (const InvalidArgument& e) {
    throw FormatError(path + ": key 'cascade': " + e.what());
  }
  return c;
}

}  // namespace

void save_model(const std::string& path, const AsmModel& model) {
  write_yaml_atomically(
      path,
      [&](cv::FileStorage& fs) {
        fs << "format" << kFormat << "format_version" << kAsmModelFormatVersion;
        fs << "scheme" << model.scheme.name;
        const TrainingInfo& i = model.info;
        fs << "producer" << i.provenance.producer << "created" << i.provenance.created;
        fs << "training"
           << "{"
           << "list_digest" << i.provenance.digest << "options" << i.options << "n_images"
           << i.n_images << "n_used" << i.n_used << "mirrored" << int(i.mirrored) << "}";
        fs << "scheme_definition"
           << "{";
        write_scheme(fs, model.scheme);
        fs << "}";
        const ShapeModel& sm = model.shape_model;
        fs << "shape_model"
           << "{"
           << "n_modes" << sm.n_modes() << "total_variance" << sm.total_variance;
        write_matrix(fs, "mean", sm.mean);
        write_matrix(fs, "eigenvalues", sm.eigenvalues);
        write_matrix(fs, "modes", sm.modes);
        fs << "}";
        const ProfileOptions& po = model.profiles.options;
        fs << "profiles"
           << "{"
           << "kind" << to_string(po.kind) << "levels" << po.levels << "half_length"
           << po.half_length << "search_half_length" << po.search_half_length << "upright"
           << int(po.upright) << "face_rms_px" << po.face_rms_px << "regularisation"
           << po.regularisation << "data"
           << "[";
        for (const auto& level : model.profiles.models) {
          const int len = po.descriptor_length();
          const int cov_size = int(level.front().inverse_cov.size());
          Eigen::MatrixXd means(level.size(), len), icov(level.size(), cov_size);
          for (size_t p = 0; p < level.size(); ++p) {
            means.row(p) = level[p].mean.transpose();
            icov.row(p) =
                Eigen::Map<const Eigen::RowVectorXd>(level[p].inverse_cov.data(), cov_size);
          }
          fs << "{";
          write_matrix(fs, "means", means, true);
          write_matrix(fs, "inverse_covariances", icov, true);
          fs << "}";
        }
        fs << "]";
        fs << "}";
        const DetectorConfig& d = model.detector;
        fs << "detector"
           << "{"
           << "cascade" << d.cascade << "scale_factor" << d.scale_factor << "min_neighbors"
           << d.min_neighbors << "min_size_px" << d.min_size_px << "max_side_px" << d.max_side_px
           << "border" << d.border << "roll_deg" << d.roll_deg;
        // Only with a fallback cascade: models without one read as before.
        if (!d.fallback_cascade.empty()) fs << "fallback_cascade" << d.fallback_cascade;
        if (d.small_min_size_px > 0) fs << "small_min_size_px" << d.small_min_size_px;
        fs << "}";
        write_mapping(fs, "detector_box", model.detector_box);
        write_mapping(fs, "points_box", model.points_box);
        if (model.fallback_box.valid()) write_mapping(fs, "fallback_box", model.fallback_box);
        if (!model.cascade.empty()) write_cascade(fs, model.cascade);
        // A cascade's maps are most of a model (7 of 8 MB as text): binary, it loads in a fraction
        // of the time.
      },
      !model.cascade.empty());
}

// The model file as written by save_model (load_model turns foreign errors into FormatError).
static AsmModel read_model_file(const std::string& path) {
  cv::FileStorage in;
  open_versioned(in, path, "model", kFormat, kAsmModelFormatVersion);
  const Reader r(in.root(), path);
  AsmModel m;
  m.scheme = read_scheme(r.node("scheme_definition"), path);
  if (r.str("scheme") != m.scheme.name)
    throw FormatError(path + ": key 'scheme' disagrees with its definition");
  const int n = m.scheme.n_points;
  m.info.provenance = {r.str("producer"), r.str("created"), r.str("training.list_digest")};
  m.info.options = r.str("training.options");
  m.info.n_images = r.integer("training.n_images");
  m.info.n_used = r.integer("training.n_used");
  m.info.mirrored = r.integer("training.mirrored") != 0;

  const int t = r.integer("shape_model.n_modes");
  if (t < 1 || t > 2 * n) throw FormatError(path + ": key 'shape_model.n_modes' out of range");
  m.shape_model.total_variance = r.real("shape_model.total_variance");
  m.shape_model.mean = r.matrix("shape_model.mean", 2 * n, 1);
  m.shape_model.eigenvalues = r.matrix("shape_model.eigenvalues", t, 1);
  m.shape_model.modes = r.matrix("shape_model.modes", 2 * n, t);

  m.profiles.options = read_profile_options(in, r, path);
  const ProfileOptions& po = m.profiles.options;
  const cv::FileNode data = r.node("profiles.data");
  if (!data.isSeq() || static_cast<int>(data.size()) != po.levels) {
    throw FormatError(path + ": key 'profiles.data' must hold " + std::to_string(po.levels) +
                      " levels");
  }
  const int len = po.descriptor_length();
  // Diagonal models store inverse variances (one column), full ones the whole inverse covariance.
  const bool diagonal = descriptor(po.kind).covariance == Covariance::kDiagonal;
  const int cov_rows = len, cov_cols = diagonal ? 1 : len;
  for (int l = 0; l < po.levels; ++l) {
    const Reader lr(data[l], path);
    const std::string prefix = "profiles.data[" + std::to_string(l) + "].";
    Eigen::MatrixXd means, icov;
    try {
      means = lr.matrix("means", n, len);
      icov = lr.matrix("inverse_covariances", n, cov_rows * cov_cols);
    } catch (const FormatError& e) {
      throw FormatError(std::string(e.what()) + " (in " + prefix + ")");
    }
    std::vector<PointProfileModel> level(n);
    for (int p = 0; p < n; ++p) {
      level[p].mean = means.row(p).transpose();
      level[p].inverse_cov =
          Eigen::Map<const Eigen::MatrixXd>(icov.row(p).eval().data(), cov_rows, cov_cols);
    }
    m.profiles.models.push_back(std::move(level));
  }
  m.detector.cascade = r.str("detector.cascade");
  m.detector.scale_factor = r.real("detector.scale_factor");
  m.detector.min_neighbors = r.integer("detector.min_neighbors");
  m.detector.min_size_px = r.integer("detector.min_size_px");
  m.detector.max_side_px = r.integer("detector.max_side_px");
  // Models made before the padded and turned search (2026-12-16) detect as they were trained.
  const cv::FileNode detector = in.root()["detector"];
  m.detector.border = detector["border"].empty() ? 0.0 : r.real("detector.border");
  m.detector.roll_deg = detector["roll_deg"].empty() ? 0.0 : r.real("detector.roll_deg");
  if (!detector["fallback_cascade"].empty())
    m.detector.fallback_cascade = r.str("detector.fallback_cascade");
  // Models before the small faces' last pass (2026-12-22, sixth session) have none.
  m.detector.small_min_size_px =
      detector["small_min_size_px"].empty() ? 0 : r.integer("detector.small_min_size_px");
  try {
    m.detector.validate();
  } catch (const InvalidArgument& e) {
    throw FormatError(path + ": key 'detector': " + e.what());
  }
  m.detector_box = read_mapping(r, "detector_box", n);
  m.points_box = read_mapping(r, "points_box", n);
  if (!in.root()["fallback_box"].empty()) m.fallback_box = read_mapping(r, "fallback_box", n);
  m.cascade = read_cascade(in, r, path, n);
  return m;
}

AsmModel load_model(const std::string& path) {
  return read_with_file_errors(path, "model", [&] { return read_model_file(path); });
}

}  // namespace mien::shape
