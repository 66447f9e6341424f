// tests/test_report_tables.cpp — the Markdown and LaTeX tables of `solve` and `faults`
// (report::to_markdown / to_latex, src/report_tables.cpp): the numbers in the cells are the
// results' to 4 decimals, every row has its table's columns, units stand in the headers,
// torques beyond their limit are bold, the LaTeX body is ASCII with names only in comments,
// and a document that is not one is refused naming its key. (Python's test_tables.py compiles
// the LaTeX with pdflatex and compares the CLI with ftforce.to_latex.)
#include "support/scenarios.hpp"

#include "ftforce/analysis.hpp"
#include "ftforce/report.hpp"
#include "ftforce/scenario.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace ftforce {
namespace {

const std::string kExamples = std::string(FTFORCE_SOURCE_DIR) + "/examples/scenarios";

// Case II, joint 2 locked, the three strategies; `manipulator_extra` is added to the
// manipulator's keys (a torque limit).
report::Report case2(const std::string& manipulator_extra = "") {
  std::string yaml = test::kCase2Yaml;
  const std::string force = "  force: [45, 70, 5]\n";
  yaml.insert(yaml.find(force) + force.size(), manipulator_extra);
  return analysis::run(load_scenario_string(yaml + "faults: [[2]]\nstrategies: [robot_first, human_first, optimal]\n",
                                            "case2.yaml", kExamples));
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// The cells of a pipe-table row, split at the '|' that are not escaped.
std::vector<std::string> cells_of(const std::string& row) {
  std::vector<std::string> out;
  std::string cell;
  for (std::size_t i = 1; i < row.size(); ++i) {
    if (row[i] == '\\' && i + 1 < row.size()) {
      cell += row.substr(i, 2);
      ++i;
    } else if (row[i] == '|') {
      const auto begin = cell.find_first_not_of(' ');
      const auto end = cell.find_last_not_of(' ');
      out.push_back(begin == std::string::npos ? "" : cell.substr(begin, end - begin + 1));
      cell.clear();
    } else {
      cell += row[i];
    }
  }
  return out;
}

// The pipe tables of a Markdown text: each a header, a delimiter row and rows, all with the
// header's number of cells.
std::vector<std::vector<std::vector<std::string>>> pipe_tables(const std::string& markdown) {
  std::vector<std::vector<std::vector<std::string>>> tables;
  bool in_table = false;
  for (const std::string& line : lines_of(markdown)) {
    if (line.empty() || line.front() != '|') {
      in_table = false;
      continue;
    }
    if (!in_table) tables.emplace_back();
    in_table = true;
    tables.back().push_back(cells_of(line));
  }
  for (const auto& t : tables) {
    EXPECT_GE(t.size(), 3u);
    for (const std::string& d : t.at(1)) EXPECT_TRUE(d == "---:" || d == ":---") << d;
    for (const auto& row : t) EXPECT_EQ(row.size(), t.front().size());
  }
  return tables;
}

std::string words(std::string text) {  // infeasible_before_fault -> infeasible before fault
  for (char& c : text) c = c == '_' ? ' ' : c;
  return text;
}

std::string fixed4(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.4f", value);
  std::string text = buffer;
  if (text == "-0.0000") text = "0.0000";
  return text;
}

// The row whose first cell is `first` (or, with `quantity`, the row of that quantity in the
// group `first` starts).
const std::vector<std::string>& row_of(const std::vector<std::vector<std::string>>& table, const std::string& first,
                                       const std::string& quantity) {
  for (std::size_t i = 2; i < table.size(); ++i) {
    if (table[i][0] != first) continue;
    for (std::size_t k = i; k < table.size() && (k == i || table[k][0].empty()); ++k) {
      if (table[k][1] == quantity) return table[k];
    }
  }
  ADD_FAILURE() << "no row " << first << " / " << quantity;
  static const std::vector<std::string> none;
  return none;
}

TEST(ReportTables, MarkdownOfASolveHoldsTheResults) {
  const report::Report r = case2();
  const std::string md = report::to_markdown(r);
  const auto tables = pipe_tables(md);
  ASSERT_EQ(tables.size(), 2u);
  const auto& forces = tables[0];
  const auto& torques = tables[1];
  EXPECT_EQ(forces[0], (std::vector<std::string>{"case", "quantity", "fx (N)", "fy (N)", "fz (N)", "norm (N)"}));
  EXPECT_EQ(torques[0],
            (std::vector<std::string>{"case", "quantity", "joint 1 (N m)", "joint 2 (N m)", "joint 3 (N m)"}));
  const auto& before = row_of(forces, "before the fault", "task force F");
  ASSERT_EQ(before.size(), 6u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(before[2 + i], fixed4(r.task_force[i]));
  const report::FaultReport& f = r.faults.at(0);
  const auto& jump = row_of(forces, "joint 2 locked", "jump at the fault dF0");
  ASSERT_EQ(jump.size(), 6u);
  EXPECT_EQ(jump[5], fixed4(f.results[0].jump_at_fault_norm));
  for (const Result& res : f.results) {
    const std::string group = std::string("joint 2 locked, ") +
                              (res.strategy == Strategy::RobotFirst ? "robot first"
                               : res.strategy == Strategy::HumanFirst ? "human first"
                                                                       : "optimal") +
                              ": " + words(to_string(res.status));
    const auto& final_jump = row_of(forces, group, "final jump dF");
    ASSERT_EQ(final_jump.size(), 6u) << group;
    for (int i = 0; i < 3; ++i) EXPECT_EQ(final_jump[2 + i], fixed4(res.final_jump[i]));
    EXPECT_EQ(final_jump[5], fixed4(res.final_jump_norm));
    const auto& change = row_of(torques, group, "torque change U");
    ASSERT_EQ(change.size(), 5u);
    EXPECT_EQ(change[2], fixed4(res.torque_change[0]));
    EXPECT_EQ(change[3], "locked");  // joint 2
    EXPECT_EQ(change[4], fixed4(res.torque_change[2]));
  }
  EXPECT_EQ(md.find("**"), std::string::npos);  // no torque limits: nothing bold
  EXPECT_EQ(md.rfind("ftforce solve: robot puma560, scenario case2.yaml", 0), 0u);
}

// Every row of every tabular has the column count of its spec (a \multicolumn{k} counts k).
void expect_tabulars_are_rectangular(const std::string& tex) {
  int tabulars = 0;
  std::size_t columns = 0;
  bool inside = false;
  for (const std::string& line : lines_of(tex)) {
    if (!line.empty() && line[0] == '%') continue;
    for (const char c : line) EXPECT_LT(static_cast<unsigned char>(c), 128u) << line;  // ASCII outside comments
    if (line.rfind("\\begin{tabular}{", 0) == 0) {
      inside = true;
      ++tabulars;
      columns = line.size() - std::string("\\begin{tabular}{}").size();
      EXPECT_EQ(line.find_first_not_of("lr", 16), line.size() - 1) << line;
      continue;
    }
    if (line == "\\end{tabular}") inside = false;
    const bool rule = line == "\\toprule" || line == "\\midrule" || line == "\\bottomrule";
    if (!inside || rule) continue;
    ASSERT_GE(line.size(), 3u);
    EXPECT_EQ(line.substr(line.size() - 3), " \\\\") << line;
    std::size_t count = 1;
    for (std::size_t i = 0; i + 1 < line.size(); ++i) {
      if (line[i] == '&' && (i == 0 || line[i - 1] != '\\')) ++count;
    }
    for (std::size_t at = line.find("\\multicolumn{"); at != std::string::npos;
         at = line.find("\\multicolumn{", at + 1)) {
      count += static_cast<std::size_t>(std::stoi(line.substr(at + 13))) - 1;
    }
    EXPECT_EQ(count, columns) << line;
  }
  EXPECT_GE(tabulars, 1);
  EXPECT_FALSE(inside);
}

TEST(ReportTables, LatexOfSolveAndFaultsIsBooktabsAndRectangular) {
  const report::Report solve = case2();
  const std::string tex = report::to_latex(solve);
  expect_tabulars_are_rectangular(tex);
  for (const char* needle : {"\\providecommand{\\toprule}{\\hline}", "\\toprule", "\\midrule", "\\bottomrule",
                             "$F_x$ (N)", "joint 2 (N\\,m)", "final jump $\\Delta F$"}) {
    EXPECT_NE(tex.find(needle), std::string::npos) << needle;
  }
  Scenario s = load_scenario_string(test::kCase2Yaml + "faults: {up_to: 2}\nstrategies: [robot_first, optimal]\n",
                                    "case2.yaml", kExamples);
  report::Report faults = analysis::run(s);
  analysis::rank_faults(faults);
  const std::string ranked = report::to_latex(faults);
  expect_tabulars_are_rectangular(ranked);
  EXPECT_NE(ranked.find("\\multicolumn{2}{c}{robot first} & \\multicolumn{2}{c}{optimal}"), std::string::npos);
  EXPECT_NE(ranked.find("% 6 fault sets; largest jump at the fault: "), std::string::npos);
  // The ranking's rows follow the report's order, worst first; the summary counts add up.
  const auto tables = pipe_tables(report::to_markdown(faults));
  ASSERT_EQ(tables.size(), 2u);
  ASSERT_EQ(tables[0].size(), 2 + faults.faults.size());
  for (std::size_t k = 0; k < faults.faults.size(); ++k) {
    EXPECT_EQ(tables[0][2 + k][0], report::locked_label(faults.faults[k].faults));
    EXPECT_EQ(tables[0][2 + k][4], fixed4(faults.faults[k].results[1].final_jump_norm));
  }
  // (The summary has over_torque_limit since issue 20, so its column is there.)
  EXPECT_EQ(tables[1][0], (std::vector<std::string>{"strategy", "recovered", "degraded", "over torque limit", "failed",
                                                    "worst: locked", "worst \\|dF\\| (N)"}));
  for (std::size_t i = 0; i < faults.summary->strategies.size(); ++i) {
    const report::StrategySummary& k = faults.summary->strategies[i];
    EXPECT_EQ(tables[1][2 + i][1], std::to_string(k.recoverable));
    EXPECT_EQ(tables[1][2 + i][2], std::to_string(k.degraded));
    EXPECT_EQ(tables[1][2 + i][3], std::to_string(k.over_torque_limit));
    EXPECT_EQ(tables[1][2 + i][4], std::to_string(k.failed));
  }
}

TEST(ReportTables, TorquesBeyondTheirLimitAreBold) {
  // Robot first puts joint 1's motor torque beyond 13 N m (G + tau + U = -14.64 N m; before the
  // fault -11.20 N m); the optimum obeys the limit.
  const report::Report r = case2("  torque_limit: [13, 20, 40]\n");
  const std::string md = report::to_markdown(r);
  const std::string tex = report::to_latex(r);
  const Result& robot = r.faults.at(0).results.at(0);
  ASSERT_NE(robot.torque_violation, 0u);
  EXPECT_NE(md.find("bold: a torque beyond the joint's limit (the limits bound the motor torque G + tau + U)"),
            std::string::npos);
  EXPECT_NE(tex.find("$\\mathbf{"), std::string::npos);
  const auto tables = pipe_tables(md);
  ASSERT_EQ(tables.size(), 2u);
  const std::string group = "joint 2 locked, robot first: " + words(to_string(robot.status));
  const auto& motor = row_of(tables[1], group, "motor torque G + tau + U");
  ASSERT_EQ(motor.size(), 5u);
  EXPECT_EQ(robot.torque_violation & 1u, 1u);
  for (int i : {0, 2}) {
    const bool over = ((robot.torque_violation >> i) & 1u) != 0;
    EXPECT_EQ(motor[2 + i].rfind("**", 0) == 0, over) << motor[2 + i];
  }
  ASSERT_GE(r.faults[0].results[2].status, Status::Ok);
  const auto& optimal = row_of(tables[1], "joint 2 locked, optimal: " + words(to_string(r.faults[0].results[2].status)),
                               "motor torque G + tau + U");
  ASSERT_EQ(optimal.size(), 5u);
  for (const std::string& cell : optimal) EXPECT_EQ(cell.find("**"), std::string::npos);
}

TEST(ReportTables, NamesAndMessagesStayInComments) {
  // A robot name with LaTeX's and Markdown's special characters: in LaTeX only in comments, in
  // Markdown escaped.
  std::string yaml = "robot:\n  name: \"arm_&%$#{x}~^|*\"\n  convention: standard\n  joints:\n"
                     "    - {type: revolute, a: 0.4, alpha: 0, d: 0, offset: 0}\n"
                     "    - {type: prismatic, a: 0, alpha: 90, theta: 0, offset: 0.1}\n"
                     "angle_unit: deg\nq: [30, 0.2]\ntask: {frame: base, components: [fx, fy], joints: [1, 2]}\n"
                     "manipulator: {force: [10, 5]}\nhuman: {force: [1, 1], limit: [5, 5]}\nfaults: [[1]]\n"
                     "strategies: [robot_first, optimal]\n";
  const report::Report r = analysis::run(load_scenario_string(yaml, "odd.yaml", kExamples));
  const std::string tex = report::to_latex(r);
  expect_tabulars_are_rectangular(tex);
  for (const std::string& line : lines_of(tex)) {
    if (line.find("arm_&") != std::string::npos) {
      EXPECT_EQ(line[0], '%') << line;
    }
  }
  EXPECT_NE(tex.find("joint 1 (N\\,m) & joint 2 (N) \\\\"), std::string::npos);  // a prismatic joint's force
  const std::string md = report::to_markdown(r);
  EXPECT_NE(md.find("| joint 1 (N m) | joint 2 (N) |"), std::string::npos);
  EXPECT_NE(md.find("robot arm\\_\\&%\\$#{x}\\~^\\|\\*,"), std::string::npos) << md;
  pipe_tables(md);
}

TEST(ReportTables, ADocumentThatIsNotOneIsRefusedByKey) {
  const std::string good = report::to_json(case2());
  EXPECT_EQ(report::document_to_markdown(good), report::to_markdown(case2()));
  auto message = [](const std::string& json) {
    try {
      (void)report::document_to_latex(json);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
  };
  EXPECT_EQ(message("{").rfind("document: not JSON: ", 0), 0u) << message("{");
  EXPECT_EQ(message("[1, 2]"), "document: expected an object (the document of ftforce solve or faults --format json)");
  EXPECT_EQ(message("{}"), "document: no key 'robot' (not a document of ftforce solve or faults --format json)");
  EXPECT_EQ(message(replaced("\"locked\": [\n        2\n      ]", "\"locked\": \"2\"")),
            "document.faults[0].locked: expected a non-empty array of joint numbers");
  EXPECT_EQ(message(replaced("\"fx\",", "\"fw\",")),
            "document.components[0]: 'fw' is not one of fx, fy, fz, mx, my, mz");
  EXPECT_EQ(message(replaced("\"robot_first\": {", "\"robot first!\": {")),
            "document.faults[0].strategies: 'robot first!' is not a name of lower-case letters and '_'");
  EXPECT_EQ(message(replaced("\"joint_types\"", "\"joint_kinds\"")),
            "document: no key 'joint_types' (not a document of ftforce solve or faults --format json)");
  EXPECT_EQ(message(replaced("\"frame\": \"tool\"", "\"frame\": \"tool frame\"")),
            "document.frame: 'tool frame' is not a name of lower-case letters and '_'");
  EXPECT_EQ(message(replaced("\"weights\": [\n    1.0", "\"weights\": [\n    \"1\"")),
            "document.weights[0]: expected a number or null");
  EXPECT_EQ(message(replaced("\"task_force\": [\n    ", "\"task_force\": [\n    50, ")),
            "document.task_force: expected an array of 3 numbers");
}

}  // namespace
}  // namespace ftforce
