// The Python module `mien` (pybind11): landmarks, FAP tables, warps, portraits and NME on numpy
// arrays. Images are uint8 arrays, H x W (grey) or H x W x 3 (BGR, as OpenCV's Python binding
// reads them); landmarks are float64 arrays of n x 2 (x, y) image coordinates. The project's
// errors become Python exceptions with the same messages: mien.FormatError and mien.IoError
// (both OSError), mien.InvalidArgument (ValueError).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "mien/core/error.hpp"
#include "mien/core/image_io.hpp"
#include "mien/core/shipped_files.hpp"
#include "mien/core/version.hpp"
#include "mien/fap/expression_set.hpp"
#include "mien/fap/fap_learn.hpp"
#include "mien/fap/fap_table_io.hpp"
#include "mien/fap/labelled_set.hpp"
#include "mien/fap/lid_refinement.hpp"
#include "mien/fap/mu.hpp"
#include "mien/fap/synthesis.hpp"
#include "mien/fap/texture_apply.hpp"
#include "mien/portrait/pipeline.hpp"
#include "mien/shape/asm_model.hpp"
#include "mien/shape/landmark_io.hpp"
#include "mien/shape/landmarker.hpp"
#include "mien/shape/metrics.hpp"
#include "mien/stylize/portrait_filter.hpp"
#include "mien/stylize/portrait_metrics.hpp"

namespace py = pybind11;
using namespace mien;

namespace {

using ImageArray = py::array_t<uint8_t, py::array::c_style | py::array::forcecast>;
using PointArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// A copy of a numpy image as a cv::Mat (8-bit, 1 or 3 channels).
cv::Mat to_mat(const ImageArray& a) {
  const py::buffer_info b = a.request();
  if (b.ndim == 2) return cv::Mat(int(b.shape[0]), int(b.shape[1]), CV_8UC1, b.ptr).clone();
  if (b.ndim == 3 && b.shape[2] == 3)
    return cv::Mat(int(b.shape[0]), int(b.shape[1]), CV_8UC3, b.ptr).clone();
  throw InvalidArgument("an image must be H x W (grey) or H x W x 3 (BGR) uint8");
}

ImageArray to_array(const cv::Mat& m) {
  const cv::Mat c = m.isContinuous() ? m : m.clone();
  std::vector<py::ssize_t> shape{c.rows, c.cols};
  if (c.channels() > 1) shape.push_back(c.channels());
  ImageArray out(shape);
  std::memcpy(out.mutable_data(), c.data, c.total() * c.elemSize());
  return out;
}

cv::Mat grey_of(const cv::Mat& m) {
  if (m.channels() == 1) return m;
  cv::Mat g;
  cv::cvtColor(m, g, cv::COLOR_BGR2GRAY);
  return g;
}

shape::Shape to_shape(const PointArray& a) {
  const py::buffer_info b = a.request();
  if (b.ndim != 2 || b.shape[1] != 2) throw InvalidArgument("landmarks must be an n x 2 array");
  shape::Points p(int(b.shape[0]), 2);
  const double* d = static_cast<const double*>(b.ptr);
  for (int i = 0; i < p.rows(); ++i) p(i, 0) = d[2 * i], p(i, 1) = d[2 * i + 1];
  return shape::Shape(p);
}

PointArray to_points(const shape::Shape& s) {
  PointArray out({py::ssize_t(s.size()), py::ssize_t(2)});
  auto w = out.mutable_unchecked<2>();
  for (int i = 0; i < s.size(); ++i) w(i, 0) = s.x(i), w(i, 1) = s.y(i);
  return out;
}

std::string shipped(const std::string& file) { return shipped_root() + "/models/" + file; }

// An ASM with its own face detector (one per object: not to be shared between threads).
class Landmarker {
 public:
  explicit Landmarker(const std::optional<std::string>& path)
      : model_(shape::load_model(path.value_or(shipped("asm_helen68.yml")))),
        detector_(model_.detector) {}
  std::vector<std::array<double, 6>> detect(const ImageArray& image) {
    std::vector<std::array<double, 6>> out;
    for (const auto& face : detector_.detect_all_sizes(grey_of(to_mat(image)))) {
      const cv::Rect2d& r = face.box;
      out.push_back({r.x, r.y, r.width, r.height, face.roll_deg, face.from_fallback ? 1.0 : 0.0});
    }
    return out;
  }
  // The landmarks from the largest detected face, or from `box` (x, y, w, h[, roll degrees[,
  // 1 when the fallback cascade found it]]) given in the detector's convention; None when no face
  // is found.
  // `search`: as mien-asm-fit --search (auto, profile, cascade, both).
  // `start_scales`, `start_scales_above`, `second_opinion_above`, `mirror_average`,
  // `cascade_restarts`, `rescue_above` and `reject_above` as mien-asm-fit's options of those
  // names (a given box is rescued as mien-asm-fit --boxes rescues its boxes).
  std::optional<PointArray> fit(const ImageArray& image,
                                const std::optional<std::vector<double>>& box,
                                const std::string& search, const std::vector<double>& start_scales,
                                double start_scales_above, double second_opinion_above,
                                bool mirror_average, int cascade_restarts, double rescue_above,
                                double reject_above) {
    const cv::Mat grey = grey_of(to_mat(image));
    shape::LocateOptions o;
    o.fit.search = shape::search_method_from_string(search);
    o.fit.start_scales = start_scales;
    o.fit.start_scales_above = start_scales_above;
    o.fit.mirror_average = mirror_average;
    o.fit.cascade_restarts = cascade_restarts;
    o.fit.rescue_above = rescue_above;
    o.fit.validate();
    if (!(second_opinion_above >= 0.0 && second_opinion_above <= 1e6))
      throw InvalidArgument("second_opinion_above must be in 0..1e6");
    o.second_opinion_above = second_opinion_above;
    if (!(reject_above >= 0.0 && reject_above <= 1e6))
      throw InvalidArgument("reject_above must be in 0..1e6");
    o.reject_above = reject_above;
    if (box) {
      if (box->size() < 4 || box->size() > 6)
        throw InvalidArgument(
            "box must be (x, y, w, h), (x, y, w, h, roll) or (x, y, w, h, roll, fallback)");
      shape::FaceBox face(cv::Rect2d((*box)[0], (*box)[1], (*box)[2], (*box)[3]),
                          box->size() >= 5 ? (*box)[4] : 0.0);
      face.from_fallback = box->size() == 6 && (*box)[5] != 0.0;
      return to_points(
          shape::locate_in_box(model_, grey, face, shape::BoxSource::kDetector, o.fit).fit->shape);
    }
    const shape::LocateResult r = shape::locate_landmarks(model_, detector_, grey, o);
    if (!r.fit) return std::nullopt;
    return to_points(r.fit->shape);
  }
  const shape::Scheme& scheme() const { return model_.scheme; }

 private:
  shape::AsmModel model_;
  shape::FaceDetector detector_;
};

fap::FapTable learn_table(const std::vector<std::string>& sets, const std::string& scheme_name,
                          const std::string& rule, const std::string& fapu,
                          const std::vector<std::string>& refine_lids) {
  const shape::Scheme scheme = shape::find_scheme(scheme_name);
  auto samples =
      fap::load_expression_sets(sets, fap::SetLayout::kAuto, scheme, shipped("asm_helen68.yml"), 0);
  if (!refine_lids.empty()) {
    fap::LidRefinementOptions lids;
    for (const auto& e : refine_lids) lids.expressions.push_back(fap::normalise_expression(e));
    fap::check_lid_expressions(samples, lids);
    fap::refine_lids(scheme, samples, lids, 0);
  }
  std::vector<fap::LabelledShape> shapes;
  for (const auto& s : samples)
    if (s.shape) shapes.push_back({s.sample.subject, s.sample.expression, *s.shape});
  fap::LearnOptions o;
  o.rule = fap::learn_rule_from_string(rule);
  o.fapu = fap::fapu_mode_from_string(fapu);
  return fap::learn_fap_table(scheme, shapes, o);
}

}  // namespace

PYBIND11_MODULE(mien, m) {
  m.doc() = "mien: portraits with expressions from one neutral photo (Song, Huang, Wang 2013)";
  m.attr("__version__") = mien::version();
  m.attr("git_commit") = mien::git_commit();
  static py::exception<FormatError> format_error(m, "FormatError", PyExc_OSError);
  static py::exception<IoError> io_error(m, "IoError", PyExc_OSError);
  static py::exception<InvalidArgument> invalid(m, "InvalidArgument", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const FormatError& e) {
      PyErr_SetString(format_error.ptr(), e.what());
    } catch (const IoError& e) {
      PyErr_SetString(io_error.ptr(), e.what());
    } catch (const InvalidArgument& e) {
      PyErr_SetString(invalid.ptr(), e.what());
    }
  });

  m.def(
      "shipped_models", [] { return shipped_root() + "/models"; },
      "the folder of the shipped ASM model, FAP table and schemes");
  m.def(
      "read_image",
      [](const std::string& path, bool grey) {
        return to_array(read_image(path, grey ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR));
      },
      py::arg("path"), py::arg("grey") = false,
      "an image file as uint8 BGR (or grey), checked as the tools check it (size cap, whole file)");
  m.def(
      "read_pts", [](const std::string& path) { return to_points(shape::read_pts(path)); },
      py::arg("path"), "a 300-W .pts file as an n x 2 array");
  m.def(
      "write_pts",
      [](const std::string& path, const PointArray& p) { shape::write_pts(path, to_shape(p)); },
      py::arg("path"), py::arg("points"), "writes an n x 2 array as a 300-W .pts file");
  m.def(
      "nme",
      [](const PointArray& pred, const PointArray& truth, const std::string& scheme,
         const std::string& normalisation) {
        return shape::nme(to_shape(pred), to_shape(truth), shape::find_scheme(scheme),
                          shape::nme_normalisation_from_string(normalisation));
      },
      py::arg("pred"), py::arg("truth"), py::arg("scheme") = "ibug68",
      py::arg("normalisation") = "corners",
      "normalised mean error: corners (outer eye corners), pupils or box (diagonal)");

  py::class_<Landmarker>(m, "Landmarker", "the ASM landmarker with its Haar face detector")
      .def(py::init<const std::optional<std::string>&>(), py::arg("model") = py::none(),
           "loads a model file (default: the shipped asm_helen68.yml)")
      .def("detect", &Landmarker::detect, py::arg("image"),
           "every face's box, large and small (as mien-asm-fit --all-faces), largest first, as "
           "(x, y, w, h, roll, fallback): roll is the face's turn in degrees, counter-clockwise "
           "on screen; fallback 1 where the model's second cascade found it")
      .def("fit", &Landmarker::fit, py::arg("image"), py::arg("box") = py::none(),
           py::arg("search") = "auto", py::arg("start_scales") = std::vector<double>{},
           py::arg("start_scales_above") = 0.0,
           py::arg("second_opinion_above") = shape::LocateOptions{}.second_opinion_above,
           py::arg("mirror_average") = false,
           py::arg("cascade_restarts") = shape::FitOptions{}.cascade_restarts,
           py::arg("rescue_above") = shape::FitOptions{}.rescue_above,
           py::arg("reject_above") = shape::LocateOptions{}.reject_above,
           "landmarks (n x 2) of the largest face, or from a detector box; None without a face; "
           "search: auto, profile (the paper's), cascade or both; the rest as mien-asm-fit's "
           "--start-scales, --start-scales-above, --second-opinion-above, --mirror-average, "
           "--cascade-restarts, --rescue-above, --reject-above")
      .def_property_readonly("points", [](const Landmarker& l) { return l.scheme().n_points; });

  py::class_<fap::FapTable>(m, "FapTable", "expression displacements in FAPU (eq 5-8)")
      .def_property_readonly("expressions",
                             [](const fap::FapTable& t) {
                               std::vector<std::string> names;
                               for (const auto& e : t.expressions) names.push_back(e.name);
                               return names;
                             })
      .def(
          "save",
          [](const fap::FapTable& t, const std::string& path) { fap::save_fap_table(path, t); },
          py::arg("path"))
      .def(
          "apply",
          [](const fap::FapTable& t, const PointArray& neutral, const std::string& expression,
             double mu, bool foreshorten) {
            fap::ApplyOptions o;
            o.mu_x = o.mu_y = mu;
            o.foreshorten = foreshorten;
            return to_points(fap::apply_expression(t, t.find(expression), to_shape(neutral), o));
          },
          py::arg("neutral"), py::arg("expression"), py::arg("mu") = 1.0,
          py::arg("foreshorten") = true,
          "the expression's landmarks for a neutral face (eq 8), exaggeration mu; foreshorten: "
          "each side's x moves scaled by that side's foreshortening (--foreshortening sides), "
          "False for eq 8 as printed");
  m.def(
      "load_fap_table",
      [](const std::optional<std::string>& path) {
        return fap::load_fap_table(path.value_or(shipped("fap_default.yml")));
      },
      py::arg("path") = py::none(), "a FAP table file (default: the shipped fap_default.yml)");
  m.def("learn_fap_table", &learn_table, py::arg("sets"), py::arg("scheme") = "ibug68",
        py::arg("rule") = "mean-shape", py::arg("fapu") = "paper",
        py::arg("refine_lids") = std::vector<std::string>(),
        "learns the table's geometry from expression sets (JAFFE names, folders or a manifest); "
        "refine_lids: expressions whose eyelids are re-placed from the photos first (as "
        "mien-fap-learn --refine-lids)");
  m.def(
      "warp",
      [](const ImageArray& photo, const PointArray& neutral, const PointArray& target,
         const std::string& scheme) {
        return to_array(fap::synthesise_expression(to_mat(photo), shape::find_scheme(scheme),
                                                   to_shape(neutral), to_shape(target))
                            .image);
      },
      py::arg("photo"), py::arg("neutral"), py::arg("target"), py::arg("scheme") = "ibug68",
      "the photo moved from its neutral landmarks to the target ones (mesh, piecewise-affine "
      "warp)");
  m.def(
      "synthesise",
      [](const ImageArray& photo, const PointArray& neutral, const std::string& expression,
         const std::optional<fap::FapTable>& table, double mu, const std::string& texture,
         bool plain_mesh, bool foreshorten) {
        const fap::FapTable t = table ? *table : fap::load_fap_table(shipped("fap_default.yml"));
        portrait::PipelineOptions o;
        o.expressions = {fap::normalise_expression(expression)};
        o.mu.mu_x = o.mu.mu_y = mu;
        o.mu.foreshorten = foreshorten;
        o.texture = fap::texture_mode_from_string(texture);
        o.stylize = false;
        o.synthesis.eye_skin = !plain_mesh;
        portrait::Pipeline pipeline(t, nullptr, o);
        const cv::Mat bgr = to_mat(photo);
        if (bgr.channels() != 3) throw InvalidArgument("synthesise needs an H x W x 3 BGR photo");
        portrait::PipelineResult r;
        try {
          r = pipeline.run(bgr, to_shape(neutral));
        } catch (const portrait::StageError& e) {
          throw InvalidArgument(e.what());  // landmarks outside the photo, a fold it cannot limit
        }
        const portrait::Frame& f = r.frames.back();
        return py::make_tuple(to_array(f.photo), to_points(f.shape));
      },
      py::arg("photo"), py::arg("neutral"), py::arg("expression"), py::arg("table") = py::none(),
      py::arg("mu") = 1.0, py::arg("texture") = "all", py::arg("plain_mesh") = false,
      py::arg("foreshorten") = true,
      "the expression photo as mien-portrait makes it (eq 8-11, the fold limit, the learned ratio "
      "image and mouth interior; texture: all, ratio, mouth or none; plain_mesh: the landmarks' "
      "mesh alone, without the finer one around the eyes, as --plain-mesh; foreshorten: as "
      "--foreshortening sides) and its landmarks, from "
      "the neutral photo and its landmarks (default table: the shipped fap_default.yml)");
  m.def(
      "stylize",
      [](const ImageArray& image, const std::string& style) {
        return to_array(
            stylize::stylize(to_mat(image),
                             stylize::portrait_style(stylize::portrait_style_from_string(style)))
                .image);
      },
      py::arg("image"), py::arg("style") = "portrait",
      "the gradient-domain portrait filter (eq 14): soft, portrait or sketch");
  m.def(
      "portrait_metrics",
      [](const ImageArray& photo, const ImageArray& portrait, const PointArray& landmarks) {
        const cv::Mat in = to_mat(photo), out = to_mat(portrait);
        const stylize::PortraitMetrics r = stylize::measure_portrait(
            in, out, stylize::face_hull_mask(in.size(), to_shape(landmarks).to_cv()));
        py::dict d;
        d["tone_shift"] = r.tone_shift;
        d["flat_texture"] = r.flat_texture;
        d["edge_contrast"] = r.edge_contrast;
        d["halo_fraction"] = r.halo_fraction;
        d["halo_max"] = r.halo_max;
        return d;
      },
      py::arg("photo"), py::arg("portrait"), py::arg("landmarks"),
      "what mien-eval portrait measures of a portrait of the photo, inside the hull of the "
      "landmarks: tone_shift (grey levels), flat_texture, edge_contrast (output over input), "
      "halo_fraction, halo_max");
}
