// move_agreement: whether the subjects' own moves agree, and its promise about held-out subjects
// (the mean of the others' moves beats no move exactly when the agreement exceeds 1 / n).
#include <gtest/gtest.h>

#include <random>

#include "mien/core/error.hpp"
#include "mien/fap/fap_learn.hpp"
#include "shipped.hpp"
#include "synthetic.hpp"

using namespace mien;
using namespace mien::fap;
using shape::Shape;

namespace {

// Every subject has the same neutral face (so the same units); subject i's "sad" face moves the
// mouth points (48-67) by moves[i] pixels, x then y per point.
std::vector<LabelledShape> set_of(const std::vector<Eigen::VectorXd>& moves) {
  std::vector<LabelledShape> set;
  const Shape neutral = test::face68(300, 250);
  for (size_t i = 0; i < moves.size(); ++i) {
    Shape sad = neutral;
    for (int k = 0; k < 20; ++k)
      sad.set(48 + k, neutral.x(48 + k) + moves[i][2 * k], neutral.y(48 + k) + moves[i][2 * k + 1]);
    const std::string id = "s" + std::to_string(i);
    set.push_back({id, "neutral", neutral});
    set.push_back({id, "sad", sad});
  }
  return set;
}

MoveAgreement agreement_of(const std::vector<LabelledShape>& set) {
  LearnOptions paired;
  paired.rule = LearnRule::kPaired;
  const FapTable table = learn_fap_table(test::ibug68_scheme(), set, paired);
  return move_agreement(table, set, "sad", test::ibug68_scheme().fap_groups);
}

// Summed over the subjects, the squared distance (in units, over the groups' coordinates) from
// each subject's own move to the mean of the others' (learned without it), and to no move.
void held_out_errors(const std::vector<LabelledShape>& set, int subjects, double& mean_error,
                     double& no_move_error) {
  LearnOptions paired;
  paired.rule = LearnRule::kPaired;
  paired.min_subjects = 1;
  mean_error = no_move_error = 0;
  for (int i = 0; i < subjects; ++i) {
    std::vector<LabelledShape> others(set), own(set.begin() + 2 * i, set.begin() + 2 * i + 2);
    others.erase(others.begin() + 2 * i, others.begin() + 2 * i + 2);
    const ExpressionTable rest = learn_fap_table(test::ibug68_scheme(), others, paired).find("sad");
    const ExpressionTable self = learn_fap_table(test::ibug68_scheme(), own, paired).find("sad");
    for (const auto& g : test::ibug68_scheme().fap_groups)
      for (int p : g.points) {
        const double d = g.axis == "x" ? self.tx[p] : self.ty[p];
        const double m = g.axis == "x" ? rest.tx[p] : rest.ty[p];
        mean_error += (d - m) * (d - m), no_move_error += d * d;
      }
  }
}

}  // namespace

TEST(MoveAgreement, SubjectsMovingAlikeAgreeFully) {
  Eigen::VectorXd move = Eigen::VectorXd::Zero(40);
  move[0] = -3, move[1] = 2, move[12] = 3, move[13] = 2;  // both mouth corners out and down
  const MoveAgreement a = agreement_of(set_of({move, move, move}));
  EXPECT_EQ(a.subjects, 3);
  EXPECT_NEAR(a.agreement, 1.0, 1e-9);
}

TEST(MoveAgreement, OppositeMovesDisagreeFully) {
  Eigen::VectorXd move = Eigen::VectorXd::Zero(40);
  move[1] = 2, move[13] = 2, move[7] = -1;
  const MoveAgreement a = agreement_of(set_of({move, -move}));
  EXPECT_EQ(a.subjects, 2);
  EXPECT_NEAR(a.agreement, -1.0, 1e-9);
}

// The documented promise, on random sets from a common move plus each subject's own: from a
// weak common move (the others' mean is noise) to a strong one, both outcomes occur.
TEST(MoveAgreement, TellsWhetherTheOthersMeanBeatsNoMoveOnALeftOutSubject) {
  std::mt19937 rng(3);
  std::normal_distribution<double> unit(0.0, 1.0);
  int carried = 0, not_carried = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const int n = 4 + trial % 5;
    const double common_size = 0.1 * (trial % 8);
    Eigen::VectorXd common(40);
    for (int k = 0; k < 40; ++k) common[k] = common_size * unit(rng);
    std::vector<Eigen::VectorXd> moves;
    for (int i = 0; i < n; ++i) {
      Eigen::VectorXd m(40);
      for (int k = 0; k < 40; ++k) m[k] = common[k] + 0.4 * unit(rng);
      moves.push_back(m);
    }
    const auto set = set_of(moves);
    const MoveAgreement a = agreement_of(set);
    double mean_error = 0, no_move_error = 0;
    held_out_errors(set, n, mean_error, no_move_error);
    ASSERT_EQ(a.subjects, n);
    EXPECT_EQ(a.agreement > 1.0 / n, mean_error < no_move_error)
        << "trial " << trial << ": agreement " << a.agreement << ", n " << n << ", held out "
        << mean_error << " against " << no_move_error;
    EXPECT_EQ(a.carries(), mean_error < no_move_error) << "trial " << trial;
    ++(a.carries() ? carried : not_carried);
  }
  EXPECT_GT(carried, 0);
  EXPECT_GT(not_carried, 0);
}

TEST(MoveAgreement, AMissingExpressionIsAnError) {
  Eigen::VectorXd move = Eigen::VectorXd::Zero(40);
  move[1] = 1;
  const auto set = set_of({move, move});
  LearnOptions paired;
  paired.rule = LearnRule::kPaired;
  const FapTable table = learn_fap_table(test::ibug68_scheme(), set, paired);
  EXPECT_THROW(move_agreement(table, set, "happy", test::ibug68_scheme().fap_groups),
               InvalidArgument);
  EXPECT_THROW(move_agreement(table, set, "neutral", test::ibug68_scheme().fap_groups),
               InvalidArgument);
}
