#include "report_header.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "mien/core/digest.hpp"
#include "mien/core/error.hpp"
#include "mien/core/provenance.hpp"
#include "mien/core/version.hpp"

namespace fs = std::filesystem;
namespace po = boost::program_options;

namespace mien::cli {
namespace {

// An option's value as JSON, for the types the tools' options have.
nlohmann::json option_value(const po::variable_value& v) {
  const boost::any& a = v.value();
  if (const auto* s = boost::any_cast<std::string>(&a)) return *s;
  if (const auto* s = boost::any_cast<std::vector<std::string>>(&a)) return *s;
  if (const auto* i = boost::any_cast<int>(&a)) return *i;
  if (const auto* i = boost::any_cast<long long>(&a)) return *i;
  if (const auto* i = boost::any_cast<unsigned>(&a)) return *i;
  if (const auto* d = boost::any_cast<double>(&a)) return *d;
  if (const auto* b = boost::any_cast<bool>(&a)) return *b;
  return "(set)";
}

std::vector<std::string> paths_of(const po::variable_value& v) {
  const boost::any& a = v.value();
  if (const auto* s = boost::any_cast<std::string>(&a)) return {*s};
  if (const auto* s = boost::any_cast<std::vector<std::string>>(&a)) return *s;
  return {};
}

}  // namespace

std::string path_digest(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    std::vector<std::string> rows;
    for (auto it = fs::recursive_directory_iterator(path, ec); !ec && it != fs::end(it);
         it.increment(ec)) {
      if (!it->is_regular_file(ec)) continue;
      rows.push_back(fs::relative(it->path(), path, ec).string() + " " +
                     std::to_string(it->file_size(ec)));
    }
    if (ec) throw IoError(path + ": cannot list: " + ec.message());
    std::sort(rows.begin(), rows.end());
    std::string all;
    for (const auto& r : rows) all += r + "\n";
    return "listing:" + fnv1a_hex(all);
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path + ": cannot read");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return fnv1a_hex(bytes.str());
}

nlohmann::json report_header(const std::string& tool, const po::variables_map& vm,
                             const std::vector<std::string>& input_options,
                             const std::vector<std::string>& left_out) {
  auto unrecorded = [&](const std::string& name) {
    return std::count(kUnrecordedOptions.begin(), kUnrecordedOptions.end(), name) > 0 ||
           std::count(left_out.begin(), left_out.end(), name) > 0;
  };
  nlohmann::json h;
  h["tool"] = tool;
  h["version"] = mien::version();
  h["commit"] = mien::git_commit();
  h["created"] = utc_timestamp();
  h["options"] = nlohmann::json::object();
  h["defaulted"] = nlohmann::json::array();
  for (const auto& [name, value] : vm) {
    if (value.empty() || unrecorded(name)) continue;
    h["options"][name] = option_value(value);
    if (value.defaulted()) h["defaulted"].push_back(name);
  }
  h["inputs"] = nlohmann::json::object();
  for (const auto& option : input_options) {
    const auto it = vm.find(option);
    if (it == vm.end() || it->second.empty()) continue;
    for (const auto& p : paths_of(it->second)) {
      std::error_code ec;
      if (!fs::exists(p, ec)) continue;  // a shipped name ("ibug68"), not a path
      try {
        h["inputs"][p] = path_digest(p);
      } catch (const std::exception&) {
        h["inputs"][p] = nullptr;
      }
    }
  }
  return h;
}

}  // namespace mien::cli
