// Leave-one-subject-out evaluation of FAP tables on a set with the same subjects neutral and
// expressed: learn on the other subjects, synthesise from this subject's neutral face, compare
// with the subject's real expression (landmarks; the photos are in warp_evaluation.hpp).
// Thread-safety: pure functions.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "mien/fap/fap_learn.hpp"
#include "mien/fap/fap_table.hpp"
#include "mien/fap/mu.hpp"

namespace mien::fap {

struct LosoOptions {
  LearnOptions learn;
  ApplyOptions apply;
  std::vector<std::string> regions = {"mouth", "brows", "eyes"};  // scheme regions; plus "all"
};

struct LosoCase {
  std::string subject, expression;
  int neutral_index = -1, expressed_index = -1;  // into the evaluated set
  shape::Shape synthesised;                      // image coordinates of the neutral photo
  shape::Shape real_aligned;  // the real expression, moved onto the neutral by its rigid points
  // Mean point error / outer-eye-corner distance of the neutral, per region and "all": of the
  // synthesised shape, and of the neutral shape itself (the "no change" baseline).
  std::map<std::string, double> error, baseline;
  // The table that made `synthesised` (in leave-one-subject-out: learned without the subject).
  std::shared_ptr<const FapTable> table;
};

// One case per subject and expression (the subject's first neutral and first expressed image).
// Subjects whose held-out training set lacks the expression (fewer than min_subjects others) are
// left out. Throws InvalidArgument when no case can be made. `learn_from`, when given, holds the
// same samples in the same order with the landmarks the tables learn from (lids re-placed from
// the photos: lid_refinement.hpp); the held-out subject is still scored against `set`.
std::vector<LosoCase> leave_one_subject_out(const shape::Scheme& scheme,
                                            const std::vector<LabelledShape>& set,
                                            const LosoOptions& options = {},
                                            const std::vector<LabelledShape>* learn_from = nullptr);

// Cases for a given table (no hold-out): every subject with a neutral face and an expression the
// table has (its first image of each). Throws InvalidArgument when no case can be made.
std::vector<LosoCase> table_cases(const FapTable& table, const std::vector<LabelledShape>& set,
                                  const LosoOptions& options = {});

// Region errors of `shape` against `truth`, normalised by `reference`'s outer eye corners.
std::map<std::string, double> region_errors(const shape::Scheme& scheme, const shape::Shape& shape,
                                            const shape::Shape& truth,
                                            const shape::Shape& reference,
                                            const std::vector<std::string>& regions);

}  // namespace mien::fap
