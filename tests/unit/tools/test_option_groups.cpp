// The tools' shared option groups and skeleton: defaults as written, one mu rule, exit codes.
#include <gtest/gtest.h>

#include <sstream>

#include "cli.hpp"
#include "option_groups.hpp"
#include "parsed_options.hpp"

namespace cli = mien::cli;
namespace po = boost::program_options;

namespace {

TEST(OptionGroups, DefaultsArePrintedAsWritten) {
  po::options_description desc;
  cli::PortraitOptionGroup portrait;
  cli::add_portrait_options(desc, portrait, true);
  std::ostringstream help;
  help << desc;
  EXPECT_NE(help.str().find("(=portrait)"), std::string::npos) << help.str();
  EXPECT_NE(help.str().find("soft (c1 0.05, c2 1.5, sigma 0.012)"), std::string::npos);
  EXPECT_NE(help.str().find("(=1e-05)"), std::string::npos);
  EXPECT_EQ(help.str().find("0.050000"), std::string::npos);
  EXPECT_NE(help.str().find("(=auto)"), std::string::npos);
}

// A style gives c1, c2 and sigma together; each one given replaces the style's.
TEST(OptionGroups, AStyleSetsTheFilterAndGivenValuesWin) {
  po::options_description desc;
  cli::PortraitOptionGroup portrait;
  cli::add_portrait_options(desc, portrait, true);
  mien::test::parsed_options(desc, {"--style", "sketch", "--c2", "1.25"});
  const auto& o = portrait.resolve();
  const auto sketch = mien::stylize::portrait_style(mien::stylize::PortraitStyle::kSketch);
  EXPECT_EQ(o.c1, sketch.c1);
  EXPECT_EQ(o.sigma, sketch.sigma);
  EXPECT_TRUE(o.grey);
  EXPECT_EQ(o.c2, 1.25);
  cli::PortraitOptionGroup bad;
  bad.style = "watercolour";
  EXPECT_THROW(bad.resolve(), mien::InvalidArgument);
}

TEST(OptionGroups, FitAndPortraitGroupsFillTheLibraryOptions) {
  po::options_description desc;
  cli::FitOptionGroup fit;
  cli::PortraitOptionGroup portrait;
  cli::add_fit_options(desc, fit);
  desc.add_options()("c1", cli::defaulted(&portrait.portrait.c1), "");
  const auto vm =
      mien::test::parsed_options(desc, {"--method", "classic", "--bound", "paper", "--prior", "0"});
  EXPECT_EQ(fit.resolve().method, mien::shape::ShapeFitMethod::kClassic);
  EXPECT_EQ(fit.fit.bound, mien::shape::BoundRule::kPaperPrinted);
  EXPECT_EQ(fit.fit.prior_px, 0.0);
  cli::FitOptionGroup bad;
  bad.method = "sideways";
  EXPECT_THROW(bad.resolve(), mien::InvalidArgument);
}

// The (mu_x, mu_y) pairs a command line gives, through a fresh group.
std::vector<mien::fap::ApplyOptions> mu_pairs(std::vector<std::string> args) {
  po::options_description desc;
  cli::MuOptionGroup mu;
  cli::add_mu_options(desc, mu, true);
  return mu.resolve(mien::test::parsed_options(desc, std::move(args)));
}

TEST(OptionGroups, OneMuRule) {
  auto pairs = mu_pairs({"--mu", "0.5,2"});
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[1].mu_y, 2.0);
  pairs = mu_pairs({"--mu-x", "1,2", "--mu-y", "3,4"});
  EXPECT_EQ(pairs[1].mu_x, 2.0);
  EXPECT_EQ(pairs[1].mu_y, 4.0);
  EXPECT_EQ(mu_pairs({}).size(), 1u);  // the default, 1
  EXPECT_THROW(mu_pairs({"--mu-x", "1"}), cli::UsageError);
  EXPECT_THROW(mu_pairs({"--mu", "2", "--mu-x", "1", "--mu-y", "1"}), cli::UsageError);
  EXPECT_THROW(mu_pairs({"--mu-x", "1,2", "--mu-y", "1"}), cli::UsageError);
  EXPECT_THROW(mu_pairs({"--mu", "1,x"}), cli::UsageError);
  EXPECT_THROW(mu_pairs({"--mu", "9"}), mien::InvalidArgument);
}

TEST(OptionGroups, ExpressionListNormalises) {
  const auto list = cli::expression_list("Happy,,surprise");
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[0], "happy");
  EXPECT_EQ(list[1], "surprised");
}

TEST(Tool, HelpIsOkBadArgumentsAreUsageErrorsAndRequireNamesTheOption) {
  auto run = [](std::vector<std::string> args) {
    cli::Tool tool("t", "t --out X");
    std::string out;
    tool.options().add_options()("out", po::value(&out), "the output");
    std::vector<char*> argv = {const_cast<char*>("t")};
    for (auto& a : args) argv.push_back(a.data());
    return tool.run(int(argv.size()), argv.data(), [&](const po::variables_map& vm) {
      cli::require(vm, "out");
      return cli::kExitOk;
    });
  };
  EXPECT_EQ(run({"--help"}), cli::kExitOk);
  EXPECT_EQ(run({"--out", "x"}), cli::kExitOk);
  EXPECT_EQ(run({}), cli::kExitUsage);
  EXPECT_EQ(run({"--bogus"}), cli::kExitUsage);
  EXPECT_EQ(run({"--threads", "two"}), cli::kExitUsage);
}

}  // namespace
