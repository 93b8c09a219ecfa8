// The tools' option descriptions parsed from a list of arguments, as a tool's command line.
#pragma once

#include <boost/program_options.hpp>
#include <string>
#include <vector>

namespace mien::test {

inline boost::program_options::variables_map parsed_options(
    const boost::program_options::options_description& desc, const std::vector<std::string>& args) {
  std::vector<const char*> argv = {"tool"};
  for (const auto& a : args) argv.push_back(a.c_str());
  boost::program_options::variables_map vm;
  boost::program_options::store(
      boost::program_options::parse_command_line(int(argv.size()), argv.data(), desc), vm);
  boost::program_options::notify(vm);
  return vm;
}

}  // namespace mien::test
