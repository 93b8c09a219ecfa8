#include "mien/shape/scheme.hpp"

#include <cstdlib>
#include <filesystem>
#include <opencv2/core.hpp>
#include <set>

#include "mien/core/error.hpp"
#include "mien/core/shipped_files.hpp"
#include "mien/core/yaml_file.hpp"
#include "mien/core/yaml_syntax.hpp"

namespace fs = std::filesystem;

namespace mien::shape {
namespace {

constexpr int kSchemeFormatVersion = 1;

std::string str(const cv::FileNode& n, const char* key, const std::string& src, bool required) {
  const cv::FileNode v = n[key];
  if (v.empty()) {
    if (required) throw FormatError(src + ": missing key '" + key + "'");
    return "";
  }
  if (!v.isString()) throw FormatError(src + ": key '" + key + "' must be a string");
  return v.string();
}

std::vector<int> ints(const cv::FileNode& v, const std::string& src, const std::string& key) {
  std::vector<int> out;
  if (v.empty()) return out;
  if (!v.isSeq()) throw FormatError(src + ": key '" + key + "' must be a list of integers");
  for (const auto& e : v) {
    if (!e.isInt()) throw FormatError(src + ": key '" + key + "' must be a list of integers");
    out.push_back(static_cast<int>(e));
  }
  return out;
}

void write_ints(cv::FileStorage& fs, const std::string& key, const std::vector<int>& v) {
  fs << key << "[:";
  for (int i : v) fs << i;
  fs << "]";
}

}  // namespace

void Scheme::validate(const std::string& src) const {
  if (name.empty()) throw FormatError(src + ": scheme has no name");
  if (n_points < 3) throw FormatError(src + ": n_points must be >= 3");
  auto check = [&](const std::vector<int>& v, const std::string& what) {
    for (int i : v) {
      if (i < 0 || i >= n_points) {
        throw FormatError(src + ": " + what + " names point " + std::to_string(i) + " outside 0.." +
                          std::to_string(n_points - 1));
      }
    }
  };
  if (static_cast<int>(mirror.size()) != n_points) {
    throw FormatError(src + ": mirror has " + std::to_string(mirror.size()) +
                      " entries, expected " + std::to_string(n_points));
  }
  check(mirror, "mirror");
  for (int i = 0; i < n_points; ++i) {
    if (mirror[mirror[i]] != i) {
      throw FormatError(src + ": mirror is not symmetric at point " + std::to_string(i));
    }
  }
  for (const auto& c : contours) check(c.points, "contour " + c.name);
  for (const auto& [k, v] : regions) check(v, "region " + k);
  for (const auto& [k, v] : subsets) {
    check(v, "subset " + k);
    if (v.empty()) throw FormatError(src + ": subset " + k + " has no points");
  }
  check(outer_eye_corners, "outer_eye_corners");
  if (outer_eye_corners.size() != 2) throw FormatError(src + ": outer_eye_corners needs 2 points");
  if (eyes.size() != 2) throw FormatError(src + ": eyes needs 2 point lists");
  for (const auto& e : eyes) check(e, "eyes");
  check(rigid_points, "rigid_points");
  for (const auto& f : fapu) {
    check(f.from, "fapu " + f.name);
    check(f.to, "fapu " + f.name);
    if (f.from.empty() || f.to.empty())
      throw FormatError(src + ": fapu " + f.name + " needs from and to");
    if (f.axis != "x" && f.axis != "y" && f.axis != "distance") {
      throw FormatError(src + ": fapu " + f.name + " axis must be x, y or distance");
    }
  }
  for (const auto& g : fap_groups) {
    check(g.points, "fap group " + std::to_string(g.id));
    if (g.axis != "x" && g.axis != "y") {
      throw FormatError(src + ": fap group " + std::to_string(g.id) + " axis must be x or y");
    }
    fapu_named(g.fapu);
  }
}

const FapuDefinition& Scheme::fapu_named(const std::string& n) const {
  for (const auto& f : fapu) {
    if (f.name == n) return f;
  }
  throw FormatError("scheme " + name + ": no FAPU named '" + n + "'");
}

Scheme read_scheme(const cv::FileNode& node, const std::string& src) {
  if (node.empty() || !node.isMap()) throw FormatError(src + ": missing scheme definition");
  Scheme s;
  s.name = str(node, "name", src, true);
  s.description = str(node, "description", src, false);
  if (!node["n_points"].isInt()) throw FormatError(src + ": missing key 'n_points'");
  s.n_points = static_cast<int>(node["n_points"]);
  s.mirror = ints(node["mirror"], src, "mirror");
  for (const auto& c : node["contours"]) {
    Contour k;
    k.name = str(c, "name", src, true);
    k.points = ints(c["points"], src, "contours." + k.name);
    k.closed = static_cast<int>(c["closed"]) != 0;
    s.contours.push_back(std::move(k));
  }
  const cv::FileNode regions = node["regions"];
  for (auto it = regions.begin(); it != regions.end(); ++it) {
    s.regions[(*it).name()] = ints(*it, src, "regions." + (*it).name());
  }
  for (const auto& k : node["subsets"]) {
    const std::string name = str(k, "name", src, true);
    if (s.subsets.count(name)) throw FormatError(src + ": subset " + name + " is given twice");
    s.subsets[name] = ints(k["points"], src, "subsets." + name);
  }
  s.outer_eye_corners = ints(node["outer_eye_corners"], src, "outer_eye_corners");
  for (const auto& e : node["eyes"]) s.eyes.push_back(ints(e, src, "eyes"));
  s.rigid_points = ints(node["rigid_points"], src, "rigid_points");
  for (const auto& f : node["fapu"]) {
    FapuDefinition d;
    d.name = str(f, "name", src, true);
    d.axis = str(f, "axis", src, true);
    d.from = ints(f["from"], src, "fapu." + d.name + ".from");
    d.to = ints(f["to"], src, "fapu." + d.name + ".to");
    s.fapu.push_back(std::move(d));
  }
  for (const auto& g : node["fap_groups"]) {
    FapGroup k;
    if (!g["id"].isInt()) throw FormatError(src + ": fap group without integer id");
    k.id = static_cast<int>(g["id"]);
    k.name = str(g, "name", src, false);
    k.points = ints(g["points"], src, "fap_groups.points");
    k.fapu = str(g, "fapu", src, true);
    k.axis = str(g, "axis", src, true);
    s.fap_groups.push_back(std::move(k));
  }
  s.validate(src);
  return s;
}

void write_scheme(cv::FileStorage& fs, const Scheme& s) {
  fs << "name" << s.name << "description" << s.description << "n_points" << s.n_points;
  write_ints(fs, "mirror", s.mirror);
  fs << "contours"
     << "[";
  for (const auto& c : s.contours) {
    fs << "{"
       << "name" << c.name;
    write_ints(fs, "points", c.points);
    fs << "closed" << int(c.closed) << "}";
  }
  fs << "]"
     << "regions"
     << "{";
  for (const auto& [k, v] : s.regions) write_ints(fs, k, v);
  fs << "}";
  if (!s.subsets.empty()) {  // only where the scheme has them: older files stay byte-identical
    fs << "subsets"
       << "[";
    for (const auto& [k, v] : s.subsets) {
      fs << "{"
         << "name" << k;
      write_ints(fs, "points", v);
      fs << "}";
    }
    fs << "]";
  }
  write_ints(fs, "outer_eye_corners", s.outer_eye_corners);
  fs << "eyes"
     << "[";
  for (const auto& e : s.eyes) {
    fs << "[:";
    for (int i : e) fs << i;
    fs << "]";
  }
  fs << "]";
  write_ints(fs, "rigid_points", s.rigid_points);
  fs << "fapu"
     << "[";
  for (const auto& f : s.fapu) {
    fs << "{"
       << "name" << f.name << "axis" << f.axis;
    write_ints(fs, "from", f.from);
    write_ints(fs, "to", f.to);
    fs << "}";
  }
  fs << "]"
     << "fap_groups"
     << "[";
  for (const auto& g : s.fap_groups) {
    fs << "{"
       << "id" << g.id << "name" << g.name;
    write_ints(fs, "points", g.points);
    fs << "fapu" << g.fapu << "axis" << g.axis << "}";
  }
  fs << "]";
}

Scheme load_scheme(const std::string& path) {
  return read_with_file_errors(path, "scheme file", [&]() -> Scheme {
    if (!fs::exists(path)) throw IoError(path + ": cannot open: no such file");
    check_yaml_syntax(path);  // before OpenCV's parser, which can loop on hostile input
    cv::FileStorage in;
    try {
      in.open(path, cv::FileStorage::READ);
    } catch (const cv::Exception&) {
      throw FormatError(path + ": not a readable YAML file");
    }
    if (!in.isOpened()) throw FormatError(path + ": not a readable YAML file");
    const cv::FileNode root = in.root();
    const std::string format = str(root, "format", path, true);
    if (format != "mien.scheme") {
      throw FormatError(path + ": format is '" + format + "', expected 'mien.scheme'");
    }
    if (!root["format_version"].isInt()) throw FormatError(path + ": missing key 'format_version'");
    const int version = static_cast<int>(root["format_version"]);
    if (version > kSchemeFormatVersion) {
      throw FormatError(path + ": format_version " + std::to_string(version) +
                        " is newer than this build reads (" + std::to_string(kSchemeFormatVersion) +
                        ")");
    }
    return read_scheme(root["scheme"], path);
  });
}

std::string shipped_scheme_dir() {
  if (const char* env = std::getenv("MIEN_SCHEME_DIR")) return env;
  return shipped_root() + "/models/schemes";
}

Scheme find_scheme(const std::string& name_or_path) {
  if (name_or_path.find('/') != std::string::npos || fs::path(name_or_path).extension() == ".yml") {
    return load_scheme(name_or_path);
  }
  const fs::path p = fs::path(shipped_scheme_dir()) / (name_or_path + ".yml");
  if (!fs::exists(p)) {
    throw InvalidArgument("find_scheme: no scheme named '" + name_or_path + "' in " +
                          shipped_scheme_dir());
  }
  return load_scheme(p.string());
}

}  // namespace mien::shape
