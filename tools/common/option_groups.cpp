#include "option_groups.hpp"

#include <sstream>

#include "cli.hpp"
#include "mien/fap/expression_set.hpp"
#include "mien/fap/fap_learn.hpp"
#include "mien/fap/mu.hpp"

namespace mien::cli {

std::vector<std::string> expression_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(fap::normalise_expression(item));
  return out;
}

std::string number_list(const std::vector<double>& values) {
  std::ostringstream out;
  for (size_t i = 0; i < values.size(); ++i) out << (i ? "," : "") << values[i];
  return out.str();
}

namespace {

std::vector<double> parse_numbers(const std::string& s, const char* option) {
  std::vector<double> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      size_t used = 0;
      out.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw UsageError(std::string(option) + ": '" + item + "' is not a number");
    }
  }
  if (out.empty()) throw UsageError(std::string(option) + ": empty list");
  return out;
}

}  // namespace

void add_fit_options(po::options_description& desc, FitOptionGroup& g) {
  shape::FitOptions& f = g.fit;
  desc.add_options()(
      "search", defaulted(&g.search),
      ("how the points are found: " + enum_choices(shape::kSearchMethodNames) +
       " (profile: the paper's search; cascade: the model's supervised descent stages; both: "
       "the cascade, then the profile search; auto: cascade when the model has one, else profile)")
          .c_str())(
      "mirror-average", po::bool_switch(&f.mirror_average),
      "cascade: also fit the mirror image and average the two (twice the cascade's time)")(
      "cascade-restarts", defaulted(&f.cascade_restarts),
      "cascade: run it again this many times, each from the mean face placed where the last run "
      "put the face (0: once; each restart costs one cascade run)")(
      "start-scales", po::value(&g.start_scales),
      "comma-separated factors, e.g. 0.8,1.25: also fit from the start box scaled by each and "
      "keep the fit that looks most like a face (its profile cost; one fit more per factor)")(
      "start-scales-above", defaulted(&f.start_scales_above),
      "with --start-scales: try them only where the first fit's profile cost is above this "
      "(0: always; the report gives each fit's cost)")(
      "rescue-above", defaulted(&f.rescue_above),
      "where a located fit's profile cost is above this, the start box may hold only part of the "
      "face: fit again from it scaled by each of --rescue-scales, keeping such a fit where it "
      "costs --rescue-gain less (0: never)")(
      "rescue-scales", defaulted(&g.rescue_scales),
      "comma-separated factors of the start box for --rescue-above")(
      "rescue-gain", defaulted(&f.rescue_gain),
      "the share of the first fit's profile cost a rescue fit must save to be kept")(
      "fit-levels", defaulted(&f.levels),
      "pyramid levels the profile search uses, counted from the finest (0: all of the model's)")(
      "method", defaulted(&g.method),
      ("shape fit: " + enum_choices(shape::kShapeFitMethodNames) +
       " (robust: Ceres, Huber, bounded)")
          .c_str())(
      "bound", defaulted(&g.bound),
      "shape parameter bound: three-sigma (|b|<=3 sqrt(l)), paper (|b|<=sqrt(3) l) or none")(
      "max-iterations", defaulted(&f.max_iterations), "per pyramid level")(
      "tolerance", defaulted(&f.tolerance_px), "convergence: mean move in level pixels")(
      "huber", defaulted(&f.huber_px), "Huber scale of the robust fit (level pixels)")(
      "prior", defaulted(&f.prior_px),
      "robust fit: Gaussian shape prior, as the point noise in level pixels at which it weighs as "
      "much as the image (0: bounds only, the paper's)")("search-half-length",
                                                         defaulted(&f.search_half_length),
                                                         "search offsets -m..m (0: the model's)");
}

const shape::FitOptions& FitOptionGroup::resolve() {
  fit.search = shape::search_method_from_string(search);
  fit.method = shape::shape_fit_method_from_string(method);
  fit.bound = shape::bound_rule_from_string(bound);
  fit.start_scales.clear();
  if (!start_scales.empty()) fit.start_scales = parse_numbers(start_scales, "--start-scales");
  fit.rescue_scales = parse_numbers(rescue_scales, "--rescue-scales");
  fit.validate();
  return fit;
}

void add_mu_options(po::options_description& desc, MuOptionGroup& g, bool lists) {
  const std::string what = lists ? "comma-separated " : "";
  desc.add_options()("mu", defaulted(&g.mu),
                     (what + "exaggeration factor(s) (eq 8), mu_x = mu_y").c_str())(
      "mu-x", po::value(&g.mu_x), (what + "mu_x (with --mu-y, pairwise)").c_str())(
      "mu-y", po::value(&g.mu_y), (what + "mu_y (with --mu-x, pairwise)").c_str())(
      "foreshortening", defaulted(&g.foreshortening),
      "sides (each side's x moves scaled by how foreshortened that side of the face is: a turned "
      "face's far side moves less) or off (eq 8 as printed, both sides alike)");
}

std::vector<fap::ApplyOptions> MuOptionGroup::resolve(const po::variables_map& vm) const {
  const bool per_axis = vm.count("mu-x") || vm.count("mu-y");
  if (per_axis && !(vm.count("mu-x") && vm.count("mu-y")))
    throw UsageError("--mu-x and --mu-y go together");
  if (per_axis && !vm["mu"].defaulted()) throw UsageError("give --mu or --mu-x/--mu-y, not both");
  std::vector<fap::ApplyOptions> out;
  if (!per_axis) {
    for (double m : parse_numbers(mu, "--mu")) out.push_back({m, m});
  } else {
    const auto xs = parse_numbers(mu_x, "--mu-x"), ys = parse_numbers(mu_y, "--mu-y");
    if (xs.size() != ys.size()) throw UsageError("--mu-x and --mu-y differ in length");
    for (size_t i = 0; i < xs.size(); ++i) out.push_back({xs[i], ys[i]});
  }
  if (foreshortening != "sides" && foreshortening != "off")
    throw UsageError("--foreshortening must be sides or off, not '" + foreshortening + "'");
  for (auto& a : out) {
    a.foreshorten = foreshortening == "sides";
    a.validate();
  }
  return out;
}

void add_learn_options(po::options_description& desc, LearnOptionGroup& g,
                       const std::string& prefix) {
  desc.add_options()(
      "rule", defaulted(&g.rule),
      (prefix +
       "mean-shape (the paper's: mean expression shape vs the mean neutral shape of the same "
       "subjects) or paired (each subject's own displacement, averaged)")
          .c_str())(
      "fapu", defaulted(&g.fapu),
      (prefix + "units: paper (each group's FAPU, Table 1), inter-ocular (ESO for all), "
                "pixels (of the normalised face, eye corners 100 px apart)")
          .c_str())("min-subjects", defaulted(&g.learn.min_subjects),
                    (prefix + "fewest subjects an expression needs").c_str())(
      "shrink", defaulted(&g.learn.shrink),
      (prefix + "shrink each point's mean move towards 0 where the subjects' own moves disagree: "
                "T * T^2 / (T^2 + shrink * spread^2 / n); 0: the paper's plain mean")
          .c_str())(
      "refine-lids", po::value(&g.refine_lids),
      (prefix + "comma-separated expressions whose eyelids are re-placed from the photos before "
                "learning (e.g. wink: the landmarks of a shape-prior landmarker close both eyes), "
                "each eye's lids searched by warping the subject's neutral photo "
                "(docs/design-notes.md, \"Lids from the photo\")")
          .c_str());
}

fap::LidRefinementOptions LearnOptionGroup::lid_refinement() const {
  fap::LidRefinementOptions o;
  o.expressions = expression_list(refine_lids);
  o.validate();
  return o;
}

const fap::LearnOptions& LearnOptionGroup::resolve() {
  learn.rule = fap::learn_rule_from_string(rule);
  learn.fapu = fap::fapu_mode_from_string(fapu);
  learn.validate();
  return learn;
}

void add_texture_learn_options(po::options_description& desc, TextureLearnOptionGroup& g,
                               const std::string& prefix) {
  desc.add_options()(
      "interior", defaulted(&g.interior),
      (prefix + "mouth interior from the open mouths: medoid (the one nearest their mean: real "
                "teeth) or mean (blurred teeth)")
          .c_str())("ratio-sigma", defaulted(&g.texture.ratio_sigma),
                    (prefix + "Gaussian smoothing of the mean log ratio, texture pixels (eye "
                              "corners 100 apart)")
                        .c_str())(
      "ratio-darken", defaulted(&g.texture.max_darken),
      (prefix + "the ratio image darkens by at most this log ratio").c_str())(
      "ratio-brighten", defaulted(&g.texture.max_brighten),
      (prefix + "the ratio image brightens by at most this log ratio").c_str())(
      "ratio-bound", defaulted(&g.ratio_bound),
      (prefix + "how the log ratio keeps within those bounds: soft (bent towards them beyond half "
                "a bound) or hard (clamped, as tables before 2026-12-19)")
          .c_str());
}

const fap::TextureLearnOptions& TextureLearnOptionGroup::resolve() {
  texture.interior = fap::interior_rule_from_string(interior);
  texture.ratio_bound = fap::ratio_bound_from_string(ratio_bound);
  texture.validate();
  return texture;
}

}  // namespace mien::cli
