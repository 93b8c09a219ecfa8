#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>

#include "mien/core/atomic_file.hpp"
#include "mien/core/error.hpp"
#include "mien/core/staged_folder.hpp"
#include "mien/core/temp_cleanup.hpp"
#include "synthetic.hpp"

namespace fs = std::filesystem;

namespace {

int entries(const std::string& dir) {
  return int(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST(StagedFolder, NothingIsVisibleBeforeTheCommit) {
  const std::string dir = mien::test::temp_dir("staged_commit");
  {
    mien::StagedFolder folder(dir + "/out");
    mien::write_text_atomically(folder.file("a.txt"), "a");
    EXPECT_FALSE(fs::exists(dir + "/out"));
    folder.commit();
  }
  EXPECT_TRUE(fs::exists(dir + "/out/a.txt"));
  EXPECT_EQ(entries(dir), 1);  // no staging folder left
}

TEST(StagedFolder, ACommitReplacesAnEarlierRunWhole) {
  const std::string dir = mien::test::temp_dir("staged_replace");
  fs::create_directories(dir + "/out");
  std::ofstream(dir + "/out/old_only.txt") << "old";
  mien::StagedFolder folder(dir + "/out");
  mien::write_text_atomically(folder.file("new.txt"), "new");
  folder.commit();
  EXPECT_TRUE(fs::exists(dir + "/out/new.txt"));
  EXPECT_FALSE(fs::exists(dir + "/out/old_only.txt"));  // no mix of two runs
  EXPECT_EQ(entries(dir), 1);
}

TEST(StagedFolder, AFolderNeverCommittedLeavesNothing) {
  const std::string dir = mien::test::temp_dir("staged_abandon");
  fs::create_directories(dir + "/out");
  std::ofstream(dir + "/out/kept.txt") << "kept";
  {
    mien::StagedFolder folder(dir + "/out");
    mien::write_text_atomically(folder.file("half.txt"), "half");
  }  // an exception between writing and committing ends here
  EXPECT_TRUE(fs::exists(dir + "/out/kept.txt"));
  EXPECT_EQ(entries(dir + "/out"), 1);
  EXPECT_EQ(entries(dir), 1);
}

TEST(StagedFolder, AFileOfTheNameIsRefused) {
  const std::string dir = mien::test::temp_dir("staged_file");
  std::ofstream(dir + "/out") << "a file";
  EXPECT_THROW(mien::StagedFolder(dir + "/out"), mien::IoError);
}

// A run ended by SIGTERM (Ctrl-C, a cluster's time limit) removes its staging folder and its
// temporary files before it ends; files already committed stay.
TEST(TempCleanup, ASignalRemovesWhatWasHalfWritten) {
  const std::string dir = mien::test::temp_dir("temp_signal");
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    mien::remove_temporaries_on_signal();
    mien::write_text_atomically(dir + "/done.txt", "done");
    mien::StagedFolder folder(dir + "/out");
    mien::write_text_atomically(folder.file("a.txt"), "a");
    std::ofstream(dir + "/half.tmp") << "half";
    const mien::TemporaryPath half(dir + "/half.tmp", mien::TemporaryPath::Kind::kFile);
    std::raise(SIGTERM);
    _exit(0);  // not reached
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGTERM);
  EXPECT_TRUE(fs::exists(dir + "/done.txt"));
  EXPECT_EQ(entries(dir), 1) << "the staging folder or the temporary file survived";
}

}  // namespace
