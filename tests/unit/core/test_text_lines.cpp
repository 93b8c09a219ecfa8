#include <gtest/gtest.h>

#include <fstream>

#include "mien/core/digest.hpp"
#include "mien/core/error.hpp"
#include "mien/core/provenance.hpp"
#include "mien/core/text_lines.hpp"
#include "synthetic.hpp"

namespace {

TEST(TextLines, TrimsSkipsAndKeepsLineNumbers) {
  const std::string path = mien::test::temp_dir("lines") + "/l.txt";
  std::ofstream(path) << "  a b \n\n# comment\n\tc\r\n";
  const auto kept = mien::read_text_lines(path, mien::Comments::kKeep);
  ASSERT_EQ(kept.size(), 3u);
  EXPECT_EQ(kept[0].text, "a b");
  EXPECT_EQ(kept[1].number, 3);
  const auto skipped = mien::read_text_lines(path, mien::Comments::kSkip);
  ASSERT_EQ(skipped.size(), 2u);
  EXPECT_EQ(skipped[1].text, "c");
  EXPECT_EQ(skipped[1].number, 4);
}

TEST(TextLines, MissingFileAndLineErrorsNameTheFile) {
  try {
    mien::read_text_lines("/nonexistent-mien/l.txt", mien::Comments::kSkip);
    FAIL() << "no throw";
  } catch (const mien::IoError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent-mien/l.txt: cannot open: no such file");
  }
  try {
    mien::throw_at_line("f.txt", 7, "bad");
  } catch (const mien::FormatError& e) {
    EXPECT_STREQ(e.what(), "f.txt:7: bad");
  }
}

TEST(TextLines, ResolvePath) {
  EXPECT_EQ(mien::resolve_path("/data/set", "img/a.jpg"), "/data/set/img/a.jpg");
  EXPECT_EQ(mien::resolve_path("/data/set", "../b.jpg"), "/data/b.jpg");
  EXPECT_EQ(mien::resolve_path("/data/set", "/abs.jpg"), "/abs.jpg");
  EXPECT_EQ(mien::resolve_path("", "a.jpg"), "a.jpg");
  EXPECT_EQ(mien::resolve_path("/x", ""), "");
  EXPECT_EQ(mien::parent_dir("/a/b/c.txt"), "/a/b");
}

TEST(Digest, KnownValues) {
  // Values computed independently (Python) with the digest's basis 1469598103934665603 and the
  // FNV 64-bit prime; the empty string is the basis itself.
  EXPECT_EQ(mien::fnv1a_hex(""), "14650fb0739d0383");
  EXPECT_EQ(mien::fnv1a_hex("a"), "44bd8ad473cd9906");
  EXPECT_EQ(mien::fnv1a_hex("mien"), "943a491a96dea46e");
  EXPECT_NE(mien::fnv1a_hex("ab"), mien::fnv1a_hex("ba"));
}

TEST(Provenance, SourceDateEpochMakesTheStamp) {
  setenv("SOURCE_DATE_EPOCH", "1796083200", 1);
  const mien::Provenance p = mien::provenance_now("tool 1.0", "abc");
  unsetenv("SOURCE_DATE_EPOCH");
  EXPECT_EQ(p.created, "2026-12-01T00:00:00Z");
  EXPECT_EQ(p.producer, "tool 1.0");
  EXPECT_EQ(p.digest, "abc");
  EXPECT_EQ(mien::utc_timestamp().size(), 20u);
}

}  // namespace
