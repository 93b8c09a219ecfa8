// The portrait filter's options (mien-stylize, mien-portrait), apart from the other option groups
// so that mien-stylize links neither the landmarker nor the FAP library (option_groups.hpp).
#pragma once

#include <boost/program_options.hpp>
#include <optional>
#include <string>
#include <vector>

#include "mien/stylize/portrait_filter.hpp"
#include "option_defaults.hpp"

namespace mien::cli {

// --c1, --c2, --sigma, --solver, --colour; with `all`, also --length-passes, --tolerance and
// --max-iterations of the solver.
// --style picks c1, c2, sigma (and grey) together; --c1, --c2, --sigma given override its values.
struct PortraitOptionGroup {
  stylize::PortraitOptions portrait;
  std::string style = stylize::to_string(stylize::PortraitStyle::kPortrait),
              solver = stylize::to_string(portrait.solver.kind),
              colour = stylize::to_string(portrait.colour);
  std::optional<double> c1, c2, sigma;
  const stylize::PortraitOptions& resolve();
  // The names of the group's options given on the command line (for contradictions).
  std::vector<std::string> given(const po::variables_map& vm) const;
};
void add_portrait_options(po::options_description& desc, PortraitOptionGroup& group, bool all);

}  // namespace mien::cli
