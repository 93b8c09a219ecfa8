// Option groups that several tools share: each adds its options to a tool's description with the
// library's defaults (printed as written: 0.05, not 0.050000000000000003) and turns what was
// given into the library's option struct, so that a default or a rule is written once.
#pragma once

#include <boost/program_options.hpp>
#include <optional>
#include <string>
#include <vector>

#include "mien/core/error.hpp"
#include "mien/fap/fap_learn.hpp"
#include "mien/fap/fap_table.hpp"
#include "mien/fap/lid_refinement.hpp"
#include "mien/fap/mu.hpp"
#include "mien/fap/texture_learn.hpp"
#include "mien/shape/fit.hpp"
#include "option_defaults.hpp"
#include "portrait_options.hpp"

namespace mien::cli {

// A comma-separated list of expression names, normalised (expression_set.hpp); empty items are
// dropped.
std::vector<std::string> expression_list(const std::string& s);

// "1.6,2,2.5": numbers as a comma-separated list (shortest form).
std::string number_list(const std::vector<double>& values);

// --method, --bound, --max-iterations, --tolerance, --huber, --prior, --search-half-length.
struct FitOptionGroup {
  shape::FitOptions fit;
  std::string method = shape::to_string(fit.method), bound = shape::to_string(fit.bound),
              search = shape::to_string(fit.search), start_scales,
              rescue_scales = number_list(fit.rescue_scales);
  const shape::FitOptions& resolve();  // parses the names and validates
};
void add_fit_options(po::options_description& desc, FitOptionGroup& group);

// --mu LIST | --mu-x LIST --mu-y LIST (eq 8), --foreshortening: one rule for every tool.
struct MuOptionGroup {
  std::string mu = "1", mu_x, mu_y, foreshortening = "sides";
  // Pairs (mu_x, mu_y), validated. Throws UsageError for contradictions or bad numbers.
  std::vector<fap::ApplyOptions> resolve(const po::variables_map& vm) const;
};
void add_mu_options(po::options_description& desc, MuOptionGroup& group, bool lists);

// --rule, --fapu, --min-subjects, --shrink, --refine-lids; `prefix` starts each help line (e.g.
// "--learn: ").
struct LearnOptionGroup {
  fap::LearnOptions learn;
  std::string rule = fap::to_string(learn.rule), fapu = fap::to_string(learn.fapu);
  std::string refine_lids;  // comma-separated expressions (empty: the lids as given)
  const fap::LearnOptions& resolve();
  fap::LidRefinementOptions lid_refinement() const;  // the expressions' names normalised
};
void add_learn_options(po::options_description& desc, LearnOptionGroup& group,
                       const std::string& prefix = "");

// --interior, --ratio-sigma, --ratio-darken, --ratio-brighten: how the textures are learned.
struct TextureLearnOptionGroup {
  fap::TextureLearnOptions texture;
  std::string interior = fap::to_string(texture.interior);
  std::string ratio_bound = fap::to_string(texture.ratio_bound);
  const fap::TextureLearnOptions& resolve();  // parses the names and validates
};
void add_texture_learn_options(po::options_description& desc, TextureLearnOptionGroup& group,
                               const std::string& prefix = "");

}  // namespace mien::cli
