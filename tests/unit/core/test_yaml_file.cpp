#include <gtest/gtest.h>

#include <fstream>

#include "mien/core/error.hpp"
#include "mien/core/yaml_file.hpp"
#include "mien/core/yaml_syntax.hpp"
#include "synthetic.hpp"

namespace {

std::string write_sample(const std::string& dir, int version) {
  const std::string path = dir + "/t.yml";
  Eigen::MatrixXd m(2, 3);
  m << 1, 2, 3, 4, 5, 6;
  mien::write_yaml_atomically(path, [&](cv::FileStorage& fs) {
    fs << "format"
       << "mien.test"
       << "format_version" << version;
    fs << "a"
       << "{"
       << "b" << 2.5 << "name"
       << "x"
       << "}";
    mien::write_matrix(fs, "m", m);
  });
  return path;
}

TEST(YamlFile, RoundTripWithDottedKeys) {
  const std::string path = write_sample(mien::test::temp_dir("yaml_rt"), 1);
  cv::FileStorage in;
  EXPECT_EQ(mien::open_versioned(in, path, "test file", "mien.test", 1), 1);
  const mien::YamlReader r(in.root(), path);
  EXPECT_DOUBLE_EQ(r.real("a.b"), 2.5);
  EXPECT_EQ(r.str("a.name"), "x");
  const Eigen::MatrixXd m = r.matrix("m", 2, 3);
  EXPECT_DOUBLE_EQ(m(1, 2), 6.0);
}

TEST(YamlFile, ErrorsNameTheFileAndTheKey) {
  const std::string path = write_sample(mien::test::temp_dir("yaml_err"), 1);
  cv::FileStorage in;
  mien::open_versioned(in, path, "test file", "mien.test", 1);
  const mien::YamlReader r(in.root(), path);
  try {
    r.real("a.missing");
    FAIL() << "no throw";
  } catch (const mien::FormatError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("a.missing"), std::string::npos);
  }
  EXPECT_THROW(r.matrix("m", 3, 3), mien::FormatError);
}

TEST(YamlFile, ForeignOrNewerFilesAreRefused) {
  const std::string dir = mien::test::temp_dir("yaml_version");
  const std::string path = write_sample(dir, 2);
  cv::FileStorage in;
  EXPECT_THROW(mien::open_versioned(in, path, "test file", "mien.test", 1), mien::FormatError);
  cv::FileStorage in2;
  EXPECT_THROW(mien::open_versioned(in2, path, "test file", "mien.other", 5), mien::FormatError);
  cv::FileStorage in3;
  EXPECT_THROW(mien::open_versioned(in3, dir + "/missing.yml", "test file", "mien.test", 1),
               mien::IoError);
}

// OpenCV allocates a matrix's declared size before reading its data, and reads a size that is
// not a number as 2^31 - 1 (fuzz_train_part: a 32 GB allocation): such sizes are refused first.
TEST(YamlFile, MatrixSizesTheDataCannotFillAreRefusedBeforeOpenCvAllocates) {
  const std::string dir = mien::test::temp_dir("yaml_matrix_size");
  const auto reading = [&](const std::string& rows, const std::string& cols) {
    const std::string path = dir + "/m.yml";
    std::ofstream(path) << "%YAML:1.0\n---\nformat: \"mien.test\"\nformat_version: 1\nm: "
                           "!!opencv-matrix\n   rows: "
                        << rows << "\n   cols: " << cols
                        << "\n   dt: d\n   data: [ 1., 2., 3., 4. ]\n";
    cv::FileStorage in;
    mien::open_versioned(in, path, "test file", "mien.test", 1);
    return mien::YamlReader(in.root(), path).matrix("m", -1, -1);
  };
  EXPECT_EQ(reading("2", "2")(1, 1), 4.0);
  for (const auto& [rows, cols] : std::vector<std::pair<std::string, std::string>>{
           {"r", "2"}, {"2", "\"x\""}, {"100000", "100000"}, {"-2", "-2"}, {"3", "2"}}) {
    try {
      reading(rows, cols);
      ADD_FAILURE() << rows << " x " << cols << " accepted";
    } catch (const mien::FormatError& e) {
      EXPECT_NE(std::string(e.what()).find("key 'm'"), std::string::npos) << e.what();
    }
  }
}

}  // namespace

namespace {

// 22 bytes that send OpenCV 4.6's FileStorage parser into an endless loop (found by fuzzing).
TEST(YamlSyntax, HostileBytesAreRefusedBeforeOpenCvSeesThem) {
  const std::string dir = mien::test::temp_dir("yaml_hostile");
  const std::string path = dir + "/hang.yml";
  std::ofstream(path) << "%YAML:1.0\n  -_\n xx -:\n";
  try {
    mien::check_yaml_syntax(path);
    FAIL() << "accepted";
  } catch (const mien::FormatError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":3: not valid YAML"), std::string::npos)
        << e.what();
  }
  cv::FileStorage in;
  EXPECT_THROW(mien::open_versioned(in, path, "test file", "mien.test", 1), mien::FormatError);
  // What OpenCV writes passes: the shipped model and a file written here.
  EXPECT_NO_THROW(
      mien::check_yaml_syntax(std::string(MIEN_SOURCE_DIR) + "/models/asm_helen68.yml"));
  EXPECT_NO_THROW(mien::check_yaml_syntax(write_sample(dir, 1)));
}

// Valid YAML that OpenCV 4.6 still loops on (found by fuzzing after the libyaml check): a document
// marker followed by a directive. Lines OpenCV's own files never hold are refused.
TEST(YamlSyntax, OnlyTheSubsetOpenCvParsesPasses) {
  const std::string dir = mien::test::temp_dir("yaml_subset");
  const std::vector<std::pair<std::string, std::string>> refused = {
      {"%YAML:1.0\n---%YAML:1.0\n-\n--\n", ":2: not valid here: '---' followed by text"},
      {"%YAML:1.0\n%TAG ! tag:x,2026:\n---\na: 1\n",
       ":2: not valid here: a directive after the first line"},
      {"%YAML:1.0\n--- a\n", ":2: not valid here: '---' followed by text"}};
  for (const auto& [text, message] : refused) {
    const std::string path = dir + "/refused.yml";
    std::ofstream(path) << text;
    try {
      mien::check_yaml_syntax(path);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const mien::FormatError& e) {
      EXPECT_NE(std::string(e.what()).find(path + message), std::string::npos) << e.what();
    }
  }
  const std::string ok = dir + "/ok.yml";
  std::ofstream(ok) << "%YAML:1.0\n--- # the document\na: 1\n...\n";
  EXPECT_NO_THROW(mien::check_yaml_syntax(ok));
  for (const char* scheme : {"ibug68", "ibug68-extended", "xm2vts68"})
    EXPECT_NO_THROW(mien::check_yaml_syntax(std::string(MIEN_SOURCE_DIR) + "/models/schemes/" +
                                            scheme + ".yml"));
}

}  // namespace
