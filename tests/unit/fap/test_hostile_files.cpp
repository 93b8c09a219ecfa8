// Files whose YAML is well formed but whose tree is not the format's (a list or a scalar where a
// map belongs): every loader answers with a FormatError naming the file, never with OpenCV's own
// exception (found by tests/fuzz/fuzz_scheme).
#include <gtest/gtest.h>

#include <fstream>

#include "mien/core/error.hpp"
#include "mien/fap/fap_table_io.hpp"
#include "mien/shape/asm_model.hpp"
#include "mien/shape/scheme.hpp"
#include "synthetic.hpp"

using namespace mien;

namespace {

std::string write(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

template <class Load>
void expect_format_error(const std::string& path, Load load) {
  try {
    load(path);
    FAIL() << path << " was accepted";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  } catch (const std::exception& e) {
    FAIL() << path << ": a foreign exception escaped: " << e.what();
  }
}

}  // namespace

TEST(HostileFiles, TreesOfTheWrongShapeAreFormatErrors) {
  const std::string dir = test::temp_dir("hostile_trees");
  const std::vector<std::string> files = {
      write(dir, "list.yml", "%YAML:1.0\n---\n- a\n- b\n"),
      write(dir, "scalar.yml", "%YAML:1.0\n---\nformat\n"),
      write(dir, "scheme_scalar.yml",
            "%YAML:1.0\n---\nformat: mien.scheme\nformat_version: 1\nscheme: 7\n"),
      write(dir, "contours_scalars.yml",
            "%YAML:1.0\n---\nformat: mien.scheme\nformat_version: 1\nscheme:\n  name: x\n  "
            "n_points: 3\n  contours: [1, 2]\n"),
      write(dir, "table_scheme_list.yml",
            "%YAML:1.0\n---\nformat: mien.fap_table\nformat_version: 2\nscheme: x\n"
            "scheme_definition: [1, 2]\n"),
      write(dir, "model_scheme_list.yml",
            "%YAML:1.0\n---\nformat: mien.asm_model\nformat_version: 1\nscheme: x\n"
            "scheme_definition: [1, 2]\n"),
  };
  for (const auto& f : files) {
    expect_format_error(f, [](const std::string& p) { shape::load_scheme(p); });
    expect_format_error(f, [](const std::string& p) { fap::load_fap_table(p); });
    expect_format_error(f, [](const std::string& p) { shape::load_model(p); });
  }
}
