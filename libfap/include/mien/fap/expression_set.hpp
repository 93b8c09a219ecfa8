// Labelled expression sets (section 2.2.2 of the paper learns from JAFFE): the three layouts the
// toolkit reads, and the normalisation of expression names.
// Thread-safety: pure functions and value types; safe from any number of threads.
#pragma once

#include <regex>
#include <string>
#include <vector>

#include "mien/core/enum_names.hpp"

namespace mien::fap {

enum class SetLayout {
  kAuto,      // a .csv file: manifest; a folder of folders: folders; else JAFFE names
  kJaffe,     // KA.AN1.39.tiff: subject KA, expression AN, take 1, number 39
  kFolders,   // <set>/<expression>/<subject>.<ext>: the same stem is the same person
  kManifest,  // CSV: image,subject,expression[,landmarks]; paths relative to the CSV's folder
  kPattern,   // one folder, names by a pattern: "{subject}_{expression}" (Yale's subject01_happy)
};
inline constexpr EnumNames<SetLayout, 5> kSetLayoutNames{{{SetLayout::kAuto, "auto"},
                                                          {SetLayout::kJaffe, "jaffe"},
                                                          {SetLayout::kFolders, "folders"},
                                                          {SetLayout::kManifest, "manifest"},
                                                          {SetLayout::kPattern, "pattern"}}};
MIEN_ENUM_FUNCTIONS(SetLayout, kSetLayoutNames, set_layout_from_string, "layout")

// The canonical name of an expression: neutral, happy, sad, surprised, angry, disgusted,
// fearful for the JAFFE codes (NE HA SA SU AN DI FE) and their usual synonyms (normal, smiling,
// ...), case-insensitive; any other name is kept as given, lower-cased.
std::string normalise_expression(const std::string& name);

struct ExpressionSample {
  std::string image;
  std::string subject;
  std::string expression;  // normalised
  std::string landmarks;   // a .pts path, or empty: beside the image if present, else fit
};

// A file-name pattern: the file stem with {subject} and {expression} (each once) where they stand
// and {*} for a part to ignore ("{subject}_{expression}", "{subject}.{expression}{*}"); the rest
// is literal. Each placeholder matches the shortest text that lets the whole stem match.
struct NamePattern {
  std::string text;
  std::regex regex;  // the pattern, literal text escaped, a group per placeholder
  int subject_group = 0, expression_group = 0;  // 0: not made by compile_name_pattern
  // The stem's subject and expression (not yet normalised); false when it does not match.
  bool match(const std::string& stem, std::string& subject, std::string& expression) const;
};
// Throws InvalidArgument naming the problem: an unknown or unclosed placeholder, {subject} or
// {expression} missing or twice, two placeholders side by side (where one ends is undefined).
NamePattern compile_name_pattern(const std::string& pattern);

// Reads the set at `path`. `pattern` (non-empty) reads a folder's names by it (the kPattern
// layout; kAuto then means kPattern). Throws IoError/FormatError naming the file or line for an
// unreadable set, an unparsable name or manifest row, and InvalidArgument for an empty set, a bad
// pattern or kPattern without one.
std::vector<ExpressionSample> read_expression_set(const std::string& path,
                                                  SetLayout layout = SetLayout::kAuto,
                                                  const std::string& pattern = "");

// The layout kAuto resolves to for `path`.
SetLayout detect_layout(const std::string& path);

}  // namespace mien::fap
