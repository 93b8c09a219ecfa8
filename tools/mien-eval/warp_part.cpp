#include "warp_part.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <set>

#include "../common/plot.hpp"
#include "mien/core/atomic_file.hpp"
#include "mien/core/error.hpp"
#include "mien/core/image_io.hpp"

namespace mien::cli {
namespace {

namespace fs = std::filesystem;
using fap::ScoredCase;
using nlohmann::json;

constexpr const char* kFormat = "mien.warp_part";
const char* const kCrops[] = {"neutral", "synthesised", "real"};

// JSON has no infinity or NaN (a PSNR of identical photos is infinite): those go as strings.
json number(double v) {
  if (std::isfinite(v)) return v;
  return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
}

double number_of(const json& j) {
  if (j.is_number()) return j.get<double>();
  const std::string s = j.get<std::string>();
  if (s == "inf") return HUGE_VAL;
  if (s == "-inf") return -HUGE_VAL;
  if (s == "nan") return std::nan("");
  throw InvalidArgument("not a number: " + s);
}

json regions(const std::map<std::string, double>& m) {
  json j = json::object();
  for (const auto& [k, v] : m) j[k] = number(v);
  return j;
}

std::map<std::string, double> regions_of(const json& j) {
  std::map<std::string, double> m;
  for (const auto& [k, v] : j.items()) m[k] = number_of(v);
  return m;
}

std::string crop_path(const std::string& dir, int place, const char* which) {
  return dir + "/crops/" + std::to_string(place) + "_" + which + ".png";
}

cv::Mat& crop_of(fap::ImageScore& i, int which) {
  return which == 0 ? i.neutral : which == 1 ? i.synthesised : i.real;
}

json case_json(const ScoredCase& s, bool cropped) {
  const fap::ImageScore& i = s.image;
  json limited = json::array();
  for (const auto& [point, fraction] : i.limited) limited.push_back({point, number(fraction)});
  return {{"place", s.place},
          {"places", s.places},
          {"subject", s.c.subject},
          {"expression", s.c.expression},
          {"mu_x", number(s.mu.mu_x)},
          {"mu_y", number(s.mu.mu_y)},
          {"error", regions(s.c.error)},
          {"baseline", regions(s.c.baseline)},
          {"failure", s.error},
          {"cropped", cropped},
          {"image",
           {{"ssim", number(i.ssim)},
            {"ssim_baseline", number(i.ssim_baseline)},
            {"psnr", number(i.psnr)},
            {"psnr_baseline", number(i.psnr_baseline)},
            {"lower_mad", number(i.lower_mad)},
            {"lower_mad_baseline", number(i.lower_mad_baseline)},
            {"lower_ssim", number(i.lower_ssim)},
            {"lower_ssim_baseline", number(i.lower_ssim_baseline)},
            {"eyes_mad", number(i.eyes_mad)},
            {"eyes_mad_baseline", number(i.eyes_mad_baseline)},
            {"eye_mad", json::array({number(i.eye_mad[0]), number(i.eye_mad[1])})},
            {"eye_mad_baseline",
             json::array({number(i.eye_mad_baseline[0]), number(i.eye_mad_baseline[1])})},
            {"ratio_applied", i.ratio_applied},
            {"interior_applied", i.interior_applied},
            {"folded", i.folded},
            {"step", number(i.step)},
            {"limited", limited}}}};
}

ScoredCase case_of(const json& j, const std::string& dir) {
  ScoredCase s;
  s.place = j.at("place").get<int>();
  s.places = j.at("places").get<int>();
  s.c.subject = j.at("subject").get<std::string>();
  s.c.expression = j.at("expression").get<std::string>();
  s.mu.mu_x = number_of(j.at("mu_x"));
  s.mu.mu_y = number_of(j.at("mu_y"));
  s.c.error = regions_of(j.at("error"));
  s.c.baseline = regions_of(j.at("baseline"));
  s.error = j.at("failure").get<std::string>();
  const json& im = j.at("image");
  fap::ImageScore& i = s.image;
  i.ssim = number_of(im.at("ssim"));
  i.ssim_baseline = number_of(im.at("ssim_baseline"));
  i.psnr = number_of(im.at("psnr"));
  i.psnr_baseline = number_of(im.at("psnr_baseline"));
  i.lower_mad = number_of(im.at("lower_mad"));
  i.lower_mad_baseline = number_of(im.at("lower_mad_baseline"));
  i.lower_ssim = number_of(im.at("lower_ssim"));
  i.lower_ssim_baseline = number_of(im.at("lower_ssim_baseline"));
  i.eyes_mad = number_of(im.at("eyes_mad"));
  i.eyes_mad_baseline = number_of(im.at("eyes_mad_baseline"));
  for (int e = 0; e < 2; ++e) {
    i.eye_mad[e] = number_of(im.at("eye_mad").at(e));
    i.eye_mad_baseline[e] = number_of(im.at("eye_mad_baseline").at(e));
  }
  i.ratio_applied = im.at("ratio_applied").get<bool>();
  i.interior_applied = im.at("interior_applied").get<bool>();
  i.folded = im.at("folded").get<int>();
  i.step = number_of(im.at("step"));
  for (const json& l : im.at("limited"))
    i.limited.push_back({l.at(0).get<int>(), number_of(l.at(1))});
  if (j.at("cropped").get<bool>())
    for (int k = 0; k < 3; ++k)
      crop_of(i, k) = read_image(crop_path(dir, s.place, kCrops[k]), cv::IMREAD_COLOR);
  return s;
}

}  // namespace

void save_warp_part(const std::string& dir, const WarpPart& part,
                    const std::vector<std::vector<const ScoredCase*>>& sheet_rows) {
  std::set<const ScoredCase*> cropped;
  for (const auto& row : sheet_rows) cropped.insert(row.begin(), row.end());
  if (!cropped.empty()) fs::create_directories(dir + "/crops");
  json cases = json::array();
  for (const ScoredCase& s : part.scored) {
    const bool crop = cropped.count(&s) > 0;
    cases.push_back(case_json(s, crop));
    if (!crop) continue;
    fap::ImageScore copy = s.image;
    for (int k = 0; k < 3; ++k) write_png(crop_path(dir, s.place, kCrops[k]), crop_of(copy, k));
  }
  const json j = {{"format", kFormat},     {"format_version", 1},           {"part", part.shard.k},
                  {"parts", part.shard.n}, {"sheet_rows", part.sheet_rows}, {"header", part.header},
                  {"cases", cases}};
  write_text_atomically(dir + "/part.json", j.dump(1) + "\n");
}

WarpPart load_warp_part(const std::string& dir) {
  const std::string path = dir + "/part.json";
  std::ifstream in(path);
  if (!in) throw IoError(path + ": cannot open the warp evaluation part");
  try {
    const json j = json::parse(in);
    if (j.at("format") != kFormat)
      throw FormatError(path + ": not a mien warp evaluation part (format " +
                        j.at("format").dump() + ")");
    if (j.at("format_version") != 1)
      throw FormatError(path + ": format_version is not one this build reads (1)");
    WarpPart p;
    p.shard.k = j.at("part").get<int>();
    p.shard.n = j.at("parts").get<int>();
    if (p.shard.n < 1 || p.shard.k < 1 || p.shard.k > p.shard.n)
      throw FormatError(path + ": part " + std::to_string(p.shard.k) + " of " +
                        std::to_string(p.shard.n));
    p.sheet_rows = j.at("sheet_rows").get<int>();
    p.header = j.at("header");
    for (const json& c : j.at("cases")) p.scored.push_back(case_of(c, dir));
    return p;
  } catch (const json::exception& e) {
    throw FormatError(path + ": not a valid warp evaluation part (" + e.what() + ")");
  } catch (const InvalidArgument& e) {  // a figure that is not a number
    throw FormatError(path + ": not a valid warp evaluation part (" + e.what() + ")");
  }
}

std::vector<ScoredCase> merge_warp_parts(const std::vector<WarpPart>& parts,
                                         const std::vector<std::string>& dirs, int sheet_rows,
                                         json& header) {
  if (parts.empty()) throw InvalidArgument("merge_warp_parts: no parts");
  // The parts of one evaluation have one header but for the time each was made.
  auto undated = [](json h) {
    if (h.contains("run")) h["run"].erase("created");
    return h;
  };
  std::map<int, std::string> seen;
  for (size_t i = 0; i < parts.size(); ++i) {
    const WarpPart& p = parts[i];
    if (p.shard.n != parts[0].shard.n || undated(p.header) != undated(parts[0].header))
      throw FormatError(dirs[i] + ": a part of another evaluation than " + dirs[0]);
    if (p.sheet_rows < sheet_rows)
      throw FormatError(dirs[i] + ": keeps the crops of " + std::to_string(p.sheet_rows) +
                        " sheet rows, the merge asks for " + std::to_string(sheet_rows));
    if (!seen.emplace(p.shard.k, dirs[i]).second)
      throw FormatError(dirs[i] + ": part " + std::to_string(p.shard.k) + " of " +
                        std::to_string(p.shard.n) + " again (also " + seen[p.shard.k] + ")");
  }
  for (int k = 1; k <= parts[0].shard.n; ++k)
    if (!seen.count(k))
      throw FormatError(dirs[0] + ": part " + std::to_string(k) + " of " +
                        std::to_string(parts[0].shard.n) + " is not given");
  std::map<int, ScoredCase> by_place;
  int places = -1;
  for (size_t i = 0; i < parts.size(); ++i)
    for (const ScoredCase& s : parts[i].scored) {
      if (places < 0) places = s.places;
      if (s.places != places || s.place < 0 || s.place >= places ||
          !by_place.emplace(s.place, s).second)
        throw FormatError(dirs[i] + ": case " + std::to_string(s.place) +
                          " is beyond the evaluation or in another part too");
    }
  if (places >= 0 && int(by_place.size()) != places)
    throw FormatError(dirs[0] + ": the parts hold " + std::to_string(by_place.size()) + " of " +
                      std::to_string(places) + " cases");
  header = parts[0].header;
  std::vector<ScoredCase> out;
  for (auto& [place, s] : by_place) out.push_back(std::move(s));
  return out;
}

}  // namespace mien::cli
