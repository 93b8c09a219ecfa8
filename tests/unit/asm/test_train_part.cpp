// Training in parts (mien-asm-train --shard and --merge): the parts of a list merge into the
// samples, and so the model, of one run; parts that do not make one list are refused.
#include <gtest/gtest.h>

#include <fstream>

#include "mien/core/error.hpp"
#include "mien/shape/train_part.hpp"
#include "stars.hpp"
#include "synthetic.hpp"

using namespace mien::shape;

namespace {

struct Split {
  mien::test::StarSet set;
  Scheme scheme = mien::test::ring_scheme(mien::test::kStarPoints);
  TrainOptions options = mien::test::star_options(DescriptorKind::kNormal);
  std::vector<TrainingPart> parts;
  std::vector<std::string> names{"a.yml", "b.yml", "c.yml"};
};

// A star set with one unreadable image, in three interleaved parts.
Split make_split(const std::string& name) {
  Split s;
  s.set = mien::test::make_star_set(name, 11, 21);
  std::ofstream(s.set.entries[4].image) << "not an image";
  s.options.mirror = true;
  for (int k = 1; k <= 3; ++k) {
    std::vector<size_t> indices;
    for (size_t i = k - 1; i < s.set.entries.size(); i += 3) indices.push_back(i);
    s.parts.push_back(collect_part(s.set.entries, indices, k, 3, s.scheme, s.options));
  }
  return s;
}

TEST(TrainPart, ThreePartsMergeIntoTheModelOfOneRun) {
  Split s = make_split("part_merge");
  const TrainResult one = train(s.set.entries, s.scheme, s.options);
  // Merged in another order than their numbers.
  std::swap(s.parts[0], s.parts[2]);
  std::swap(s.names[0], s.names[2]);
  const TrainingSamples merged = merge_parts(s.parts, s.names, s.scheme, s.options);
  EXPECT_EQ(merged.n_listed, 11);
  EXPECT_EQ(merged.used.size(), 10u);
  ASSERT_EQ(merged.skipped.size(), 1u);
  EXPECT_EQ(merged.skipped[0].image, s.set.entries[4].image);
  const TrainResult parts = train_from_samples(merged, s.scheme, s.options);
  EXPECT_EQ(parts.model.shape_model.modes, one.model.shape_model.modes);
  EXPECT_EQ(parts.model.profiles.models[1][3].inverse_cov,
            one.model.profiles.models[1][3].inverse_cov);
  EXPECT_EQ(parts.model.info.provenance.digest, one.model.info.provenance.digest);
  EXPECT_EQ(parts.report.skipped.size(), one.report.skipped.size());
}

TEST(TrainPart, APartFileReadsBackAsWritten) {
  Split s = make_split("part_file");
  // As a detector's and a fallback cascade's boxes would have placed them.
  s.parts[1].samples.used[0].in_detector_box = s.parts[1].samples.used[0].shape;
  s.parts[1].samples.used[1].in_fallback_box = s.parts[1].samples.used[1].shape;
  const std::string path = mien::test::temp_dir("part_file_io") + "/part.yml";
  save_training_part(path, s.parts[1]);
  const TrainingPart back = load_training_part(path);
  EXPECT_EQ(back.part, 2);
  EXPECT_EQ(back.list_digest, s.parts[1].list_digest);
  EXPECT_EQ(back.samples.used_at, s.parts[1].samples.used_at);
  EXPECT_EQ(back.samples.skipped_at, s.parts[1].samples.skipped_at);
  EXPECT_TRUE(back.samples.profiles == s.parts[1].samples.profiles);
  ASSERT_EQ(back.samples.used.size(), s.parts[1].samples.used.size());
  EXPECT_EQ(back.samples.used[0].shapes_for_model[1].points(),
            s.parts[1].samples.used[0].shapes_for_model[1].points());
  ASSERT_TRUE(back.samples.used[0].in_detector_box && back.samples.used[1].in_fallback_box);
  EXPECT_FALSE(back.samples.used[0].in_fallback_box || back.samples.used[1].in_detector_box);
  EXPECT_EQ(back.samples.used[1].in_fallback_box->points(),
            s.parts[1].samples.used[1].shape.points());
}

TEST(TrainPart, PartsThatDoNotMakeOneListAreRefusedByName) {
  const Split s = make_split("part_refuse");
  const auto refused = [&](std::vector<TrainingPart> parts, const std::string& expected,
                           const TrainOptions& o) {
    try {
      merge_parts(parts, std::vector<std::string>(s.names.begin(), s.names.begin() + parts.size()),
                  s.scheme, o);
      ADD_FAILURE() << "accepted; expected: " << expected;
    } catch (const mien::FormatError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  refused({s.parts[0], s.parts[1]}, "part 3 of 3 is not given", s.options);
  refused({s.parts[0], s.parts[1], s.parts[1]}, "c.yml: part 2 of 3 again (also b.yml)", s.options);
  TrainOptions other = s.options;
  other.profile.half_length += 1;
  refused(s.parts, "a.yml: sampled with other options", other);
  std::vector<TrainingPart> foreign = s.parts;
  foreign[2].list_digest = "0000000000000000";
  refused(foreign, "c.yml: a part of another list", s.options);
  std::vector<TrainingPart> overlap = s.parts;
  overlap[1].samples.used_at[0] = overlap[0].samples.used_at[0];
  refused(overlap, "b.yml: image 0 of the list is beyond it or in another part too", s.options);
}

TEST(TrainPart, HostilePartFilesAreFormatErrors) {
  const Split s = make_split("part_hostile");
  const std::string dir = mien::test::temp_dir("part_hostile_files");
  save_training_part(dir + "/good.yml", s.parts[0]);
  std::ifstream in(dir + "/good.yml");
  const std::string good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto edited = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    const std::string path = dir + "/bad.yml";
    std::ofstream(path) << text;
    return path;
  };
  EXPECT_THROW(load_training_part(edited("part: 1", "part: 9")), mien::FormatError);
  EXPECT_THROW(load_training_part(edited("images_held: 4", "images_held: 5")), mien::FormatError);
  EXPECT_THROW(load_training_part(edited("count: 8.", "count: 9.")), mien::FormatError);
  EXPECT_THROW(load_training_part(edited("at: 0", "at: 11")), mien::FormatError);
  EXPECT_THROW(load_training_part(edited("images_held: 4", "images_held: 4\nx: [")),
               mien::FormatError);
  EXPECT_THROW(load_training_part(dir + "/none.yml"), mien::IoError);
}

}  // namespace
