#include "outputs.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "../common/cli.hpp"
#include "../common/draw.hpp"
#include "../common/plot.hpp"
#include "../common/report_header.hpp"
#include "../common/sheet.hpp"
#include "mien/core/atomic_file.hpp"
#include "mien/core/error.hpp"
#include "mien/core/parallel.hpp"
#include "mien/core/staged_folder.hpp"
#include "mien/shape/landmark_io.hpp"

namespace fs = std::filesystem;

namespace mien::portrait_tool {
namespace {

using portrait::StageError;

// report.json: where the landmarks came from, mu, per expression what the fold limit did (which
// points it held back, and to what fraction of their move), the stages' times and the files.
std::string report_json(const RunFacts& facts, const PipelineResult& r, const PipelineOptions& o,
                        const std::vector<std::string>& files, double writing_ms) {
  nlohmann::json j;
  j["run"] = facts.run;
  j["input"] = facts.input;
  try {
    j["input_digest"] = cli::path_digest(facts.input);
  } catch (const std::exception&) {
    j["input_digest"] = nullptr;
  }
  j["landmarks"] = facts.landmarks;
  j["mu_x"] = o.mu.mu_x;
  j["mu_y"] = o.mu.mu_y;
  j["texture"] = mien::fap::to_string(o.texture);
  j["mean_face_units"] = r.mean_face_units;
  j["warnings"] = r.warnings;
  j["expressions"] = nlohmann::json::array();
  for (size_t i = 1; i < r.frames.size(); ++i) {
    const auto& f = r.frames[i];
    nlohmann::json limited = nlohmann::json::array();
    double least = 1.0;  // the smallest share of its move any point kept
    for (const auto& [point, fraction] : f.limited) {
      limited.push_back({{"point", point}, {"fraction", fraction}});
      least = std::min(least, fraction);
    }
    j["expressions"].push_back({{"name", f.name},
                                {"folding_triangles", f.folded},
                                {"held_back_points", limited},
                                {"effective_mu",
                                 {{"x", o.mu.mu_x},
                                  {"y", o.mu.mu_y},
                                  {"least_x", o.mu.mu_x * least},
                                  {"least_y", o.mu.mu_y * least}}},
                                {"ratio_image_pixels", f.ratio_pixels},
                                {"eye_skin", f.eye_skin},
                                {"mouth",
                                 {{"filled", f.mouth.applied},
                                  {"learned_interior", f.mouth.learned},
                                  {"own_teeth", f.mouth.own_teeth},
                                  {"own_interior", f.mouth.own_interior},
                                  {"shaded_pixels", f.mouth.shaded_pixels},
                                  {"opening_area", f.mouth.opening_area},
                                  {"neutral_teeth_fraction", f.mouth.teeth_fraction}}}});
  }
  j["ms"] = {{"landmarks", r.landmarks_ms},
             {"expressions", r.expressions_ms},
             {"portraits", r.portraits_ms},
             {"writing", writing_ms}};
  j["files"] = files;
  return j.dump(2) + "\n";
}

// The files an earlier run's report.json says it wrote (none if it cannot be read).
std::set<std::string> files_listed_in(const std::string& report) {
  std::set<std::string> files;
  std::ifstream in(report);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (!j.is_object() || !j.contains("files") || !j["files"].is_array()) return files;
  for (const auto& f : j["files"])
    if (f.is_string()) files.insert(f.get<std::string>());
  return files;
}

}  // namespace

std::vector<std::string> output_names(const std::vector<std::string>& expressions, bool stylize,
                                      bool overlay) {
  std::vector<std::string> frames = {"neutral"};
  frames.insert(frames.end(), expressions.begin(), expressions.end());
  std::vector<std::string> names;
  for (const auto& f : frames) {
    names.push_back(f + ".pts");
    names.push_back(f + ".png");
    if (stylize) names.push_back(f + "_portrait.png");
    if (overlay) names.push_back(f + "_landmarks.png");
  }
  names.push_back("sheet.png");
  names.push_back("report.json");
  return names;
}

void check_replaceable(const std::string& dir, const std::vector<std::string>& names) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return;
  if (!fs::is_directory(dir, ec))
    throw cli::UsageError(dir + ": exists and is not a folder: refusing to replace it");
  std::set<std::string> ours(names.begin(), names.end());
  const auto listed = files_listed_in(dir + "/report.json");
  ours.insert(listed.begin(), listed.end());
  ours.insert("report.json");
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (!ours.count(name) || !entry.is_regular_file(ec)) {
      throw cli::UsageError(dir + " holds " + name +
                            ", which mien-portrait did not write: refusing to replace the folder "
                            "(move it away, or choose another --out)");
    }
  }
  if (ec) throw IoError(dir + ": cannot read: " + ec.message());
}

double write_input_folder(const std::string& dir, const RunFacts& facts, const PipelineResult& r,
                          const PipelineOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  // The sheet first: what can fail before a file is written fails before any is.
  cv::Mat sheet;
  try {
    sheet = cli::figure4_sheet(r);
  } catch (const std::exception& e) {
    throw StageError("sheet", e.what());
  }
  StagedFolder folder(dir);
  std::vector<std::string> files;
  std::vector<std::pair<std::string, cv::Mat>> pngs;
  for (const auto& f : r.frames) {
    mien::shape::write_pts(folder.file(f.name + ".pts"), f.shape);
    files.push_back(f.name + ".pts");
    pngs.push_back({f.name + ".png", f.photo});
    if (options.stylize) pngs.push_back({f.name + "_portrait.png", f.portrait});
    if (facts.overlay_scheme)
      pngs.push_back({f.name + "_landmarks.png",
                      cli::draw_landmarks(f.photo, f.shape, *facts.overlay_scheme)});
  }
  pngs.push_back({"sheet.png", sheet});
  // PNG encoding is the slowest part of writing: spread over the threads.
  std::vector<std::string> write_errors(pngs.size());
  mien::parallel_for(int(pngs.size()), options.threads, [&](int i) {
    try {
      cli::write_png(folder.file(pngs[i].first), pngs[i].second);
    } catch (const std::exception& e) {
      write_errors[i] = e.what();
    }
  });
  for (const auto& e : write_errors)
    if (!e.empty()) throw IoError(e);
  for (const auto& p : pngs) files.push_back(p.first);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  write_text_atomically(folder.file("report.json"), report_json(facts, r, options, files, ms));
  folder.commit();
  return ms;
}

}  // namespace mien::portrait_tool
