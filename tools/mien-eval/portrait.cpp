// mien-eval portrait: what the portrait filter does to faces, as numbers (the tone kept, the fine
// texture flattened, the long outlines' contrast, halos), measured inside the hull of each face's
// landmarks (libstylize/portrait_metrics.hpp).
#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>

#include "../common/cli.hpp"
#include "../common/plot.hpp"
#include "../common/portrait_options.hpp"
#include "../common/report_header.hpp"
#include "eval.hpp"
#include "mien/core/atomic_file.hpp"
#include "mien/core/error.hpp"
#include "mien/core/image_io.hpp"
#include "mien/core/parallel.hpp"
#include "mien/shape/landmark_io.hpp"
#include "mien/stylize/portrait_metrics.hpp"

namespace cli = mien::cli;
namespace fs = std::filesystem;
namespace po = boost::program_options;
using namespace mien;

namespace {

struct FaceResult {
  std::string name, error;
  double megapixels = 0;
  stylize::PortraitMetrics m;
};

struct Summary {
  int faces = 0;
  double tone_mean = 0, tone_worst = 0, texture_mean = 0, texture_worst = 0, edge_mean = 0,
         edge_least = 1e9, halo_fraction_worst = 0, halo_max = 0;
};

Summary summarise(const std::vector<FaceResult>& faces) {
  Summary s;
  for (const auto& f : faces) {
    if (!f.error.empty()) continue;
    ++s.faces;
    s.tone_mean += f.m.tone_shift;
    s.tone_worst = std::max(s.tone_worst, f.m.tone_shift);
    s.texture_mean += f.m.flat_texture;
    s.texture_worst = std::max(s.texture_worst, f.m.flat_texture);
    s.edge_mean += f.m.edge_contrast;
    s.edge_least = std::min(s.edge_least, f.m.edge_contrast);
    s.halo_fraction_worst = std::max(s.halo_fraction_worst, f.m.halo_fraction);
    s.halo_max = std::max(s.halo_max, f.m.halo_max);
  }
  if (s.faces > 0) {
    s.tone_mean /= s.faces;
    s.texture_mean /= s.faces;
    s.edge_mean /= s.faces;
  } else {
    s.edge_least = 0;
  }
  return s;
}

void write_report(const std::string& out, const std::vector<FaceResult>& faces, const Summary& s,
                  nlohmann::json run) {
  cli::ensure_output_dir(out);
  std::ostringstream per;
  per << "image,megapixels,tone_shift,flat_texture,edge_contrast,halo_fraction,halo_max,error\n"
      << std::setprecision(6);
  for (const auto& f : faces) {
    per << f.name << ',' << f.megapixels;
    if (f.error.empty())
      per << ',' << f.m.tone_shift << ',' << f.m.flat_texture << ',' << f.m.edge_contrast << ','
          << f.m.halo_fraction << ',' << f.m.halo_max << ",\n";
    else
      per << ",,,,,,\"" << f.error << "\"\n";
  }
  write_text_atomically(out + "/per_image.csv", per.str());
  // summary.csv and report.json's summary: the same named figures, in one order.
  const std::pair<const char*, double> figures[] = {{"tone_shift_mean", s.tone_mean},
                                                    {"tone_shift_worst", s.tone_worst},
                                                    {"flat_texture_mean", s.texture_mean},
                                                    {"flat_texture_worst", s.texture_worst},
                                                    {"edge_contrast_mean", s.edge_mean},
                                                    {"edge_contrast_least", s.edge_least},
                                                    {"halo_fraction_worst", s.halo_fraction_worst},
                                                    {"halo_max", s.halo_max}};
  std::ostringstream header, row;
  row << std::setprecision(6) << s.faces;
  header << "faces";
  nlohmann::json summary = {{"faces", s.faces}};
  for (const auto& [name, value] : figures) {
    header << ',' << name;
    row << ',' << value;
    summary[name] = value;
  }
  write_text_atomically(out + "/summary.csv", header.str() + "\n" + row.str() + "\n");
  nlohmann::json j;
  j["run"] = std::move(run);
  j["measured_in"] = "the convex hull of each face's landmarks";
  j["summary"] = summary;
  write_text_atomically(out + "/report.json", j.dump(2) + "\n");
}

// The faces of every set; with several sets each named <set>_<stem> (London's neutral/001 and
// smiling/001 would write and read one <name>.png). Two faces of one name are refused.
std::vector<shape::ListEntry> named_entries(const std::vector<std::string>& data) {
  std::vector<shape::ListEntry> entries;
  for (const auto& d : data)
    for (auto& e : shape::read_dataset(d)) {
      if (data.size() > 1) {
        fs::path set(d);
        if (set.filename().empty()) set = set.parent_path();  // "dir/"
        e.name = set.stem().string() + "_" + shape::entry_name(e);
      }
      entries.push_back(std::move(e));
    }
  std::set<std::string> names;
  for (const auto& e : entries)
    if (!names.insert(shape::entry_name(e)).second)
      throw cli::UsageError("two faces are named " + shape::entry_name(e) +
                            ": their outputs would overwrite each other; give sets of different "
                            "folder names");
  return entries;
}

}  // namespace

int eval_portrait(int argc, char** argv) {
  cli::Tool tool("mien-eval portrait",
                 "mien-eval portrait --data DIR|LIST|XML [--data ...] [--style S] [--out DIR]");
  std::vector<std::string> data;
  std::string out, portraits, measure;
  cli::PortraitOptionGroup portrait;
  tool.options().add_options()(
      "data", po::value(&data)->composing(),
      "faces with landmarks: a folder of images with .pts, a list file or an imglab .xml "
      "(repeatable)")("out,o", po::value(&out),
                      "write per_image.csv, summary.csv and report.json here")(
      "portraits", po::value(&portraits), "also write each face's portrait here, as <name>.png")(
      "measure", po::value(&measure),
      "measure the portraits already in this folder (<name>.png, of the photo's size: another "
      "filter's, or a resized one) instead of running the filter");
  cli::add_portrait_options(tool.options(), portrait, true);
  return tool.run(argc, argv, [&](const po::variables_map& vm) -> int {
    if (data.empty()) throw cli::UsageError("give at least one --data DIR|LIST|XML");
    const stylize::PortraitOptions& options = portrait.resolve();
    const std::vector<shape::ListEntry> entries = named_entries(data);
    if (entries.empty()) throw IoError(data.front() + ": no images");
    if (!measure.empty() && (!portraits.empty() || !portrait.given(vm).empty()))
      throw cli::UsageError(
          "--measure reads portraits made elsewhere: give neither --portraits "
          "nor filter options");
    if (!portraits.empty()) {
      cli::ensure_output_dir(portraits);
      for (const auto& e : entries)  // a PNG set written into its own folder
        cli::check_not_input(portraits + "/" + shape::entry_name(e) + ".png", {e.image});
    }
    std::vector<FaceResult> faces(entries.size());
    // One face per thread.
    parallel_for(int(entries.size()), resolve_threads(tool.common().threads), [&](int i) {
      const auto& e = entries[size_t(i)];
      FaceResult& f = faces[size_t(i)];
      f.name = shape::entry_name(e);
      try {
        const auto landmarks = shape::load_landmarks(e);
        if (!landmarks) throw FormatError(e.image + ": no landmarks beside the image");
        const cv::Mat photo = read_image(e.image, cv::IMREAD_COLOR);
        f.megapixels = double(photo.total()) / 1e6;
        const cv::Mat drawn = measure.empty()
                                  ? stylize::stylize(photo, options).image
                                  : read_image(measure + "/" + f.name + ".png", cv::IMREAD_COLOR);
        if (drawn.size() != photo.size())
          throw FormatError(measure + "/" + f.name + ".png: not of the photo's size");
        f.m = stylize::measure_portrait(photo, drawn,
                                        stylize::face_hull_mask(photo.size(), landmarks->to_cv()));
        if (!portraits.empty()) cli::write_png(portraits + "/" + f.name + ".png", drawn);
      } catch (const std::runtime_error& err) {  // FormatError, IoError: this face only
        f.error = err.what();
      }
    });
    int failed = 0;
    for (const auto& f : faces)
      if (!f.error.empty()) {
        std::cerr << tool.name() << ": " << f.error << "\n";
        ++failed;
      }
    const Summary s = summarise(faces);
    if (s.faces == 0) throw IoError(data.front() + ": no face could be measured");
    std::cout << std::fixed << std::setprecision(3) << "faces: " << s.faces
              << "\ntone shift (grey levels): mean " << s.tone_mean << ", worst " << s.tone_worst
              << "\nflat texture kept: mean " << s.texture_mean << ", worst " << s.texture_worst
              << "\nedge contrast: mean " << s.edge_mean << ", least " << s.edge_least
              << "\nhalo: worst fraction " << s.halo_fraction_worst << ", largest excess "
              << s.halo_max << " grey levels\n";
    if (!out.empty())
      write_report(out, faces, s, cli::report_header(tool.name(), vm, {"data", "config"}));
    return failed ? cli::kExitSomeFailed : cli::kExitOk;
  });
}
