#include "portrait_options.hpp"

#include "mien/core/enum_names.hpp"

namespace mien::cli {

namespace {

// The style's values as the help shows them: "soft (c1 0.05, c2 1.5, sigma 0.012), ...".
std::string style_help() {
  std::string text = "the look: ";
  for (const auto& row : stylize::kPortraitStyleNames) {
    const auto o = stylize::portrait_style(row.value);
    text += std::string(row.name) + " (c1 " + format_number(o.c1) + ", c2 " + format_number(o.c2) +
            ", sigma " + format_number(o.sigma) + (o.grey ? ", grey" : "") + "), ";
  }
  return text + "each value replaced by --c1, --c2, --sigma where given";
}

// A number option without a default: set only when given.
po::typed_value<double>* optional_number(std::optional<double>& target) {
  return po::value<double>()->notifier([&target](double v) { target = v; });
}

}  // namespace

void add_portrait_options(po::options_description& desc, PortraitOptionGroup& g, bool all) {
  stylize::PortraitOptions& o = g.portrait;
  desc.add_options()("style", defaulted(&g.style), style_help().c_str())(
      "c1", optional_number(g.c1),
      "portrait data weight (>= 0): how closely the result keeps the input's colours")(
      "c2", optional_number(g.c2), "portrait contrast exaggeration of long edges (>= 1)")(
      "sigma", optional_number(g.sigma),
      "portrait abstraction (> 0): larger removes more edges (luminance units per px)")(
      "solver", defaulted(&g.solver), enum_choices(stylize::kSolverKindNames).c_str())(
      "colour", defaulted(&g.colour),
      "luminance (filter the luma, keep the chroma) or per-channel");
  if (!all) return;
  desc.add_options()("length-passes", defaulted(&o.edges.length_passes),
                     "long edges: the tangent integration reaches about 2^passes px each way")(
      "halo-radius", defaulted(&o.halo_radius),
      "halo guard: each pixel kept within the input's range this many px around (0: off, the "
      "raw eq 14)")("tolerance", defaulted(&o.solver.tolerance),
                    "pcg: relative residual to stop at")(
      "max-iterations", defaulted(&o.solver.max_iterations), "pcg: iteration cap");
}

const stylize::PortraitOptions& PortraitOptionGroup::resolve() {
  const stylize::PortraitOptions style_options =
      stylize::portrait_style(stylize::portrait_style_from_string(style));
  portrait.c1 = c1.value_or(style_options.c1);
  portrait.c2 = c2.value_or(style_options.c2);
  portrait.sigma = sigma.value_or(style_options.sigma);
  portrait.grey = style_options.grey;
  portrait.solver.kind = stylize::solver_kind_from_string(solver);
  portrait.colour = stylize::colour_mode_from_string(colour);
  portrait.validate();
  return portrait;
}

std::vector<std::string> PortraitOptionGroup::given(const po::variables_map& vm) const {
  std::vector<std::string> out;
  for (const char* name : {"style", "c1", "c2", "sigma", "solver", "colour", "length-passes",
                           "halo-radius", "tolerance", "max-iterations"})
    if (vm.count(name) && !vm[name].defaulted()) out.push_back(std::string("--") + name);
  return out;
}

}  // namespace mien::cli
