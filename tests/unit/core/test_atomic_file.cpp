#include <gtest/gtest.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "mien/core/atomic_file.hpp"
#include "mien/core/error.hpp"
#include "synthetic.hpp"

namespace fs = std::filesystem;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(AtomicFile, WritesAndReplacesWhole) {
  const std::string dir = mien::test::temp_dir("atomic_write");
  const std::string path = dir + "/out.txt";
  mien::write_text_atomically(path, "first\n");
  EXPECT_EQ(slurp(path), "first\n");
  mien::write_text_atomically(path, "second\n");
  EXPECT_EQ(slurp(path), "second\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(AtomicFile, AFailedWriteLeavesTheOldFileAndNoTemporary) {
  const std::string dir = mien::test::temp_dir("atomic_fail");
  const std::string path = dir + "/out.txt";
  mien::write_text_atomically(path, "kept\n");
  EXPECT_THROW(mien::write_atomically(path,
                                      [](const std::string& tmp) {
                                        std::ofstream(tmp) << "partial";
                                        throw std::runtime_error("interrupted");
                                      }),
               std::runtime_error);
  EXPECT_EQ(slurp(path), "kept\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(AtomicFile, UnwritableFolderIsAnIoError) {
  EXPECT_THROW(mien::write_text_atomically("/nonexistent-folder-mien/x.txt", "x"), mien::IoError);
}

TEST(AtomicFile, SameFileSeesThroughDotDot) {
  const std::string dir = mien::test::temp_dir("atomic_same");
  mien::write_text_atomically(dir + "/a.txt", "a");
  fs::create_directories(dir + "/sub");
  EXPECT_TRUE(mien::same_file(dir + "/a.txt", dir + "/sub/../a.txt"));
  EXPECT_FALSE(mien::same_file(dir + "/a.txt", dir + "/b.txt"));
}

}  // namespace

namespace {

// A temporary file left by a killed run names its program; it is hidden and ends in .tmp.
TEST(AtomicFile, TemporaryFilesNameTheirProgram) {
  const std::string dir = mien::test::temp_dir("atomic_name");
  std::string seen;
  mien::write_atomically(dir + "/out.txt", [&](const std::string& tmp) {
    seen = fs::path(tmp).filename().string();
    std::ofstream(tmp) << "x";
  });
  EXPECT_EQ(seen.rfind(".out.txt.", 0), 0u) << seen;
  EXPECT_NE(seen.find(program_invocation_short_name), std::string::npos) << seen;
  EXPECT_EQ(seen.substr(seen.size() - 4), ".tmp");
  EXPECT_EQ(slurp(dir + "/out.txt"), "x");
}

}  // namespace
