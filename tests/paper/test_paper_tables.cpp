// tests/paper/test_paper_tables.cpp — the paper's case studies, number by number.
// The printed values are typed here from the paper (the paper, cited in docs/paper-reproduction.md),
// independently of src/paper.cpp, so a typo in either shows. Jumps are printed by the paper
// as the shortfall F - F~ = -dF (NOTES.md, convention 5).
#include "ftforce/paper.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ftforce {
namespace {

constexpr double kPrinted = 0.01;  // the tables print two decimals

struct Expected {
  double torque_first, torque_third;  // joints 1 and 3 (joint 2 is locked)
  Eigen::Vector3d shortfall_at_fault, manipulator, human, shortfall_final;
};

Result run(const paper::CaseStudy& cs, Strategy strategy, Prefer prefer = Prefer::Robot) {
  SolverOptions options;
  options.prefer = prefer;
  Solver solver(cs.chain, cs.task, options);
  EXPECT_EQ(solver.set_state(cs.state), Status::Ok);
  Result r;
  solver.solve(cs.faults, strategy, r);
  return r;
}

void expect_table(const Result& r, const Expected& e, bool third_components_printed) {
  EXPECT_NEAR(r.torque[0], e.torque_first, kPrinted);
  EXPECT_NEAR(r.torque[2], e.torque_third, kPrinted);
  EXPECT_EQ(r.locked, 0b010u);  // "Locked"
  const int shown = third_components_printed ? 3 : 2;
  for (int i = 0; i < shown; ++i) {
    EXPECT_NEAR(-r.jump_at_fault[i], e.shortfall_at_fault[i], kPrinted) << "component " << i;
    EXPECT_NEAR(r.manipulator_force[i], e.manipulator[i], kPrinted) << "component " << i;
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(r.human_force[i], e.human[i], kPrinted) << "component " << i;
    EXPECT_NEAR(-r.final_jump[i], e.shortfall_final[i], kPrinted) << "component " << i;
  }
}

TEST(Paper, CaseOneTorquesAreTableTwo) {
  const paper::CaseStudy cs = paper::case_one();
  Solver solver(cs.chain, cs.task);
  ASSERT_EQ(solver.set_state(cs.state), Status::Ok);
  EXPECT_NEAR(solver.torque()[0], 13.03, kPrinted);
  EXPECT_NEAR(solver.torque()[1], 43.59, kPrinted);
  EXPECT_NEAR(solver.torque()[2], 21.00, kPrinted);
  EXPECT_EQ(solver.rank(), 2);  // planar arm, task [Fx Fy Fz]: Fz is never produced
}

TEST(Paper, CaseTwoTorquesAreTableSix) {
  const paper::CaseStudy cs = paper::case_two();
  Solver solver(cs.chain, cs.task);
  ASSERT_EQ(solver.set_state(cs.state), Status::Ok);
  EXPECT_NEAR(solver.torque()[0], -11.20, kPrinted);
  EXPECT_NEAR(solver.torque()[1], -13.83, kPrinted);
  EXPECT_NEAR(solver.torque()[2], -19.33, kPrinted);
  EXPECT_EQ(solver.rank(), 3);
}

TEST(Paper, TableThreeRobotFirst) {
  expect_table(run(paper::case_one(), Strategy::RobotFirst),
               {48.74, 89.32, {32.11, 55.17, 0}, {45, 70, 0}, {5, 10, 0}, {0, 0, 0}}, true);
}

TEST(Paper, TableFourHumanFirst) {
  expect_table(run(paper::case_one(), Strategy::HumanFirst),
               {34.89, 71.26, {32.11, 55.17, 0}, {30, 60, 0}, {20, 20, 0}, {0, 0, 0}}, true);
}

TEST(Paper, TableSevenRobotFirst) {
  const Result r = run(paper::case_two(), Strategy::RobotFirst);
  expect_table(r, {-14.64, -12.41, {-1.52, 24.44, 0}, {29.86, 70.00, 0}, {20, 10, -13.91}, {0.14, 0, 0}}, false);
  EXPECT_EQ(r.status, Status::Degraded);
  EXPECT_NEAR(r.final_jump_norm, 0.1446, 1e-4);
  EXPECT_EQ(r.human_saturated, 0b001u);  // fx at the human's 20 N
}

// Table 8 cannot be reproduced (NOTES.md): its manipulator force + human force is not the
// task force. This pins what the consistent computation of Strategy II gives instead, and
// that the printed table is indeed inconsistent.
TEST(Paper, TableEightConsistentComputation) {
  const Result r = run(paper::case_two(), Strategy::HumanFirst);
  EXPECT_NEAR(r.torque[0], -13.6225, 1e-4);
  EXPECT_NEAR(r.torque[2], -17.8589, 1e-4);
  EXPECT_LE((Eigen::Vector3d(r.human_force) - Eigen::Vector3d(3.4837, 20, -20)).norm(), 1e-4);
  EXPECT_LE((Eigen::Vector3d(r.manipulator_force) - Eigen::Vector3d(42.9772, 60, 34.4191)).norm(), 1e-4);
  EXPECT_LE((Eigen::Vector3d(r.final_jump) - Eigen::Vector3d(-3.5391, 0, 4.4191)).norm(), 1e-4);
  EXPECT_NEAR(r.final_jump_norm, 5.6616, 1e-4);
  EXPECT_EQ(r.status, Status::Degraded);
  // The printed table: manipulator [21.87, 97.44, ?] + human [6.52, -14.44, -20] should equal
  // F = [50, 80, 10] minus the printed shortfall [21.87, 0, -27.30]. In y it gives
  // 97.44 - 14.44 + 0 = 83, not 80: the printed numbers contradict each other.
  const double printed_y = 97.44 - 14.44 + 0.0;
  EXPECT_GT(std::abs(printed_y - 80.0), 1.0);
  // ...and its human y moved from 10 to -14.44 although the shortfall in y was +24.44.
  EXPECT_LT(-14.44 - 10.0, 0.0);
  EXPECT_GT(-r.jump_at_fault[1], 0.0);
}

TEST(Paper, ReproductionCountsEveryPrintedValue) {
  const paper::Reproduction rep = paper::reproduce();
  ASSERT_EQ(rep.tables.size(), 4u);
  for (const paper::Table& t : rep.tables) {
    for (const paper::Cell& c : t.cells) {
      if (t.reproducible && c.printed) {
        EXPECT_TRUE(c.agrees()) << "Table " << t.number << " " << paper::to_string(c.quantity) << " " << c.index;
      }
    }
  }
  // Tables 3, 4, 7: 40 printed numbers, all reproduced; Table 8: 12 printed, 4 of them
  // (the jump at fault, the human's fz and the jump's fy) agree with the consistent result.
  EXPECT_EQ(rep.printed_count(), 52);
  EXPECT_EQ(rep.reproduced_count(), 44);
}

// Issue: the optimum of Eq. (32) under the human's limits. Case I: zero jump as the paper;
// Case II: zero jump where both paper strategies leave one.
TEST(Paper, OptimalReachesZeroJumpInBothCases) {
  for (Prefer prefer : {Prefer::Robot, Prefer::Human}) {
    const Result one = run(paper::case_one(), Strategy::Optimal, prefer);
    const Result two = run(paper::case_two(), Strategy::Optimal, prefer);
    EXPECT_EQ(one.status, Status::Ok);
    EXPECT_EQ(two.status, Status::Ok);
    EXPECT_LE(one.final_jump_norm, 1e-9);
    EXPECT_LE(two.final_jump_norm, 1e-9);
    for (int i = 0; i < 3; ++i) {
      EXPECT_LE(std::abs(two.human_force[i]), 20 + 1e-9);
    }
  }
  EXPECT_NEAR(run(paper::case_two(), Strategy::RobotFirst).final_jump_norm, 0.1446, 1e-4);
  EXPECT_NEAR(run(paper::case_two(), Strategy::HumanFirst).final_jump_norm, 5.6616, 1e-4);
}

// In Case I the optimum is not unique; the preference picks the paper's own answers:
// prefer robot = Table 3 (no human change), prefer human = Table 4 (least torque change).
TEST(Paper, OptimalPreferencePicksThePapersAnswerInCaseOne) {
  const Result robot = run(paper::case_one(), Strategy::Optimal, Prefer::Robot);
  const Result human = run(paper::case_one(), Strategy::Optimal, Prefer::Human);
  const Result table3 = run(paper::case_one(), Strategy::RobotFirst);
  const Result table4 = run(paper::case_one(), Strategy::HumanFirst);
  EXPECT_LE((robot.torque - table3.torque).norm(), 1e-9);
  EXPECT_LE((robot.human_force - table3.human_force).norm(), 1e-9);
  EXPECT_LE((human.torque - table4.torque).norm(), 1e-9);
  EXPECT_LE((human.human_force - table4.human_force).norm(), 1e-9);
}

}  // namespace
}  // namespace ftforce
