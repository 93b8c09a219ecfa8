// The FAP table file: format mien.fap_table (docs/formats.md).
#include "mien/fap/fap_table_io.hpp"

#include "mien/core/error.hpp"
#include "mien/core/yaml_file.hpp"
#include "texture_io.hpp"

namespace mien::fap {
namespace {

constexpr const char* kFormat = "mien.fap_table";

void write_strings(cv::FileStorage& fs, const std::string& key, const std::vector<std::string>& v) {
  fs << key << "[";
  for (const auto& s : v) fs << s;
  fs << "]";
}

}  // namespace

void save_fap_table(const std::string& path, const FapTable& t) {
  write_yaml_atomically(path, [&](cv::FileStorage& fs) {
    fs << "format" << kFormat << "format_version" << kFapTableFormatVersion;
    fs << "scheme" << t.scheme.name;
    fs << "producer" << t.provenance.producer << "created" << t.provenance.created << "set_digest"
       << t.provenance.digest;
    fs << "rule" << to_string(t.rule) << "fapu" << to_string(t.fapu_mode);
    fs << "n_neutral_images" << t.n_neutral_images << "n_neutral_subjects" << t.n_neutral_subjects;
    fs << "scheme_definition"
       << "{";
    shape::write_scheme(fs, t.scheme);
    fs << "}";
    write_matrix(fs, "reference", t.reference.points());
    write_strings(fs, "units_x", t.units.x);
    write_strings(fs, "units_y", t.units.y);
    fs << "expressions"
       << "[";
    for (const auto& e : t.expressions) {
      fs << "{"
         << "name" << e.name << "n_subjects" << e.n_subjects << "n_images" << e.n_images;
      Eigen::MatrixXd m(e.tx.size(), 4);
      m << e.tx, e.ty, e.spread_x, e.spread_y;
      // Columns: T(x), T(y), spread of T(x), spread of T(y); one row per landmark.
      write_matrix(fs, "t", m);
      fs << "}";
    }
    fs << "]";
    if (!t.textures.empty()) detail::write_textures(fs, t.textures);
  });
}

// The table file as written by save_fap_table (load_fap_table turns foreign errors into
// FormatError).
static FapTable read_table_file(const std::string& path) {
  cv::FileStorage in;
  open_versioned(in, path, "FAP table", kFormat, kFapTableFormatVersion);
  const YamlReader r(in.root(), path);
  FapTable t;
  t.scheme = shape::read_scheme(r.node("scheme_definition"), path);
  if (r.str("scheme") != t.scheme.name)
    throw FormatError(path + ": key 'scheme' disagrees with its definition");
  const int n = t.scheme.n_points;
  t.provenance = {r.str("producer"), r.str("created"), r.str("set_digest")};
  try {
    t.rule = learn_rule_from_string(r.str("rule"));
    t.fapu_mode = fapu_mode_from_string(r.str("fapu"));
  } catch (const InvalidArgument& e) {
    throw FormatError(path + ": " + e.what());
  }
  t.n_neutral_images = r.integer("n_neutral_images");
  t.n_neutral_subjects = r.integer("n_neutral_subjects");
  t.reference = shape::Shape(shape::Points(r.matrix("reference", n, 2)));
  t.units.x = r.strings("units_x", n);
  t.units.y = r.strings("units_y", n);
  for (const auto* units : {&t.units.x, &t.units.y}) {
    for (const auto& u : *units) {
      if (u.empty() || u == kPixelUnit) continue;
      try {
        t.scheme.fapu_named(u);
      } catch (const std::exception&) {
        throw FormatError(path + ": unit '" + u + "' is not a FAPU of scheme " + t.scheme.name);
      }
    }
  }
  const cv::FileNode list = r.node("expressions");
  if (!list.isSeq() || list.size() == 0)
    throw FormatError(path + ": key 'expressions' must be a non-empty list");
  for (size_t i = 0; i < list.size(); ++i) {
    const YamlReader er(list[int(i)], path);
    ExpressionTable e;
    const std::string where = " (in expressions[" + std::to_string(i) + "])";
    try {
      e.name = er.str("name");
      e.n_subjects = er.integer("n_subjects");
      e.n_images = er.integer("n_images");
      const Eigen::MatrixXd m = er.matrix("t", n, 4);
      e.tx = m.col(0);
      e.ty = m.col(1);
      e.spread_x = m.col(2);
      e.spread_y = m.col(3);
    } catch (const FormatError& ex) {
      throw FormatError(std::string(ex.what()) + where);
    }
    t.expressions.push_back(std::move(e));
  }
  t.textures = detail::read_textures(in.root()["textures"], path);
  for (const auto& e : t.textures.expressions)
    if (!t.has(e.name))
      throw FormatError(path + ": a texture for '" + e.name + "', which the table does not have");
  return t;
}

FapTable load_fap_table(const std::string& path) {
  return read_with_file_errors(path, "FAP table", [&] { return read_table_file(path); });
}

}  // namespace mien::fap
