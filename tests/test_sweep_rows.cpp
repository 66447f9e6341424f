// tests/test_sweep_rows.cpp — ftforce/sweep.hpp, the sweep's poses and rows shared by the CLI
// and the Python package: slices [begin, end) keep the global pose index and join into the
// whole document byte for byte (what the Dask chunks rely on), for every thread count; a path
// given as text reads as the file; each summary row's worst entries equal the fault table
// (analysis::run + rank_faults) at that pose; bad options are std::invalid_argument with the
// CLI's message. (Sorts after test_bvls.cpp, as the linking order needs.)
#include "support/cli.hpp"
#include "support/scenarios.hpp"

#include "ftforce/analysis.hpp"
#include "ftforce/report.hpp"
#include "ftforce/scenario.hpp"
#include "ftforce/sweep.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace ftforce {
namespace {

namespace fs = std::filesystem;

const std::string kCase2 = test::kCase2Yaml + "faults: {up_to: 2}\n";

Scenario parse(const std::string& yaml) { return load_scenario_string(yaml, "case.yaml", ""); }

sweep::PoseSpec grid(const std::string& text) {
  sweep::PoseSpec spec;
  spec.grid = text;
  return spec;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  for (std::string c; std::getline(in, c, ',');) out.push_back(c);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

TEST(SweepRows, SlicesJoinIntoTheWholeDocumentForEveryThreadCount) {
  const Scenario s = parse(kCase2);
  for (const bool per_fault : {false, true}) {
    const sweep::Plan plan(s, grid("2:0:120:7,3:-60:60:5"), per_fault);
    ASSERT_EQ(plan.size(), 35u);
    for (const sweep::Format format : {sweep::Format::Csv, sweep::Format::Json}) {
      const std::string whole = sweep::run_text(plan, 0, plan.size(), format);
      for (const int threads : {1, 2, 3}) {
        analysis::SweepOptions options;
        options.threads = threads;
        // One writer over three slices, as a streamed consumer of chunks would use it.
        sweep::RowWriter writer(plan, format);
        std::string joined = writer.begin();
        std::vector<std::size_t> indices;
        for (const auto& [begin, end] : {std::pair<std::size_t, std::size_t>{0, 10}, {10, 11}, {11, 99}}) {
          (void)plan.run(begin, end, [&](const analysis::PoseOutcome& p, std::size_t index) {
            indices.push_back(index);
            writer.append(p, index, joined);
          }, options);
        }
        joined += writer.end();
        EXPECT_EQ(joined, whole) << "threads " << threads << " per_fault " << per_fault;
        ASSERT_EQ(indices.size(), plan.size());
        for (std::size_t i = 0; i < indices.size(); ++i) EXPECT_EQ(indices[i], i);
      }
    }
    // A slice's own document: the header, then its rows with their global index.
    const std::vector<std::string> all = lines(sweep::run_text(plan, 0, plan.size(), sweep::Format::Csv));
    const std::vector<std::string> part = lines(sweep::run_text(plan, 20, 22, sweep::Format::Csv));
    const std::size_t per_pose = per_fault ? s.faults.size() : 1;
    ASSERT_EQ(part.size(), 1 + 2 * per_pose);
    EXPECT_EQ(part[0], all[0]);
    for (std::size_t k = 1; k < part.size(); ++k) EXPECT_EQ(part[k], all[20 * per_pose + k]);
    EXPECT_EQ(cells(part[1])[0], "20");
  }
}

TEST(SweepRows, SummaryRowsEqualTheFaultTableAtEachPose) {
  const Scenario s = parse(kCase2);
  const sweep::Plan plan(s, grid("2:30:90:4,3:-20:40:3"), false);
  const std::vector<std::string> columns = plan.columns();
  const auto column = [&](const std::string& name) {
    for (std::size_t c = 0; c < columns.size(); ++c)
      if (columns[c] == name) return c;
    ADD_FAILURE() << "no column " << name;
    return std::size_t{0};
  };
  const std::vector<std::string> rows = lines(sweep::run_text(plan, 0, plan.size(), sweep::Format::Csv));
  ASSERT_EQ(rows.size(), 1 + plan.size());
  for (std::size_t i = 0; i < plan.size(); ++i) {
    // The reference: the scenario moved to the pose (the grid's degrees written into q), run
    // and ranked as `ftforce faults` does.
    JointVector q, q_out;
    plan.fill(i, q, q_out);
    Scenario moved = s;
    moved.state.q = q;
    report::Report r = analysis::run(moved);
    analysis::rank_faults(r);
    const report::FaultSummary& summary = *r.summary;
    const std::vector<std::string> row = cells(rows[1 + i]);
    ASSERT_EQ(row.size(), columns.size()) << rows[1 + i];
    EXPECT_EQ(row[column("pose")], std::to_string(i));
    EXPECT_EQ(row[column("status")], to_string(r.status));
    EXPECT_EQ(row[column("fault_sets")], std::to_string(summary.fault_sets));
    EXPECT_EQ(row[column("worst_jump_at_fault")], report::exact_number(summary.worst_jump_at_fault));
    EXPECT_EQ(row[column("worst_jump_at_fault_locked")], report::locked_label(summary.worst_jump_locked));
    for (const report::StrategySummary& k : summary.strategies) {
      const std::string name(to_string(k.strategy));
      EXPECT_EQ(row[column(name + "_worst_final_jump")], report::exact_number(k.worst_final_jump)) << name;
      EXPECT_EQ(row[column(name + "_worst_locked")], report::locked_label(k.worst)) << name;
      EXPECT_EQ(row[column(name + "_recoverable")], std::to_string(k.recoverable)) << name;
      EXPECT_EQ(row[column(name + "_over_torque_limit")], std::to_string(k.over_torque_limit)) << name;
      EXPECT_EQ(row[column(name + "_failed")], std::to_string(k.failed)) << name;
    }
  }
}

TEST(SweepRows, PathTextReadsAsTheFile) {
  const fs::path dir = test::scratch_dir("sweep_rows_path");
  const std::string text = "t,q1,q2,q3,q4,q5,q6\n0,25,60,10,0,0,0\n\n0.25,25,61.5,-3,0,0,0\n";
  const fs::path file = dir / "path.csv";
  std::ofstream(file, std::ios::binary) << text;
  const Scenario s = parse(kCase2);
  sweep::PoseSpec by_file;
  by_file.path = file.string();
  sweep::PoseSpec by_text;
  by_text.path = file.string();
  by_text.has_path_text = true;
  by_text.path_text = text;
  const sweep::Plan a(s, by_file, true), b(s, by_text, true);
  EXPECT_TRUE(a.has_t());
  EXPECT_EQ(a.columns(), b.columns());
  EXPECT_EQ(sweep::run_text(a, 0, a.size(), sweep::Format::Csv), sweep::run_text(b, 0, b.size(), sweep::Format::Csv));
  EXPECT_EQ(a.size(), 2u);
  // An error in the text names the file and line as the file's would.
  by_text.path_text = "q1,q2,q3,q4,q5,q6\n1,2,3\n";
  try {
    const sweep::Plan bad(s, by_text, false);
    FAIL() << "a short row was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "--path " + file.string() + ":2: 3 values, the header has 6");
  }
  fs::remove_all(dir);
}

TEST(SweepRows, BadOptionsAreInvalidArgumentWithTheCliMessage) {
  const Scenario s = parse(kCase2);
  const std::vector<std::pair<sweep::PoseSpec, std::string>> cases = {
      {grid("2:0:1"), "--grid entry 1 '2:0:1' is not J:FROM:TO:COUNT"},
      {grid("7:0:1:2"), "--grid entry 1 joint '7' is not a whole number in 1..6"},
      {grid("2:0:1:2, 2:3:4:2"), "--grid: joint 2 is named twice"},
      {grid("2:.inf:1:2"), "--grid entry 1 FROM '.inf' is not a finite number"},
      {grid("2:1e999:1:2"), "--grid entry 1 FROM '1e999' is out of range (larger in magnitude than 1.8e308)"},
      {{}, "give exactly one of --grid, --samples, --path, --cartesian-grid"},
  };
  for (const auto& [spec, message] : cases) {
    try {
      const sweep::Plan plan(s, spec, false);
      ADD_FAILURE() << "accepted: " << message;
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), message);
    }
  }
  sweep::PoseSpec seed_only;
  seed_only.seed = "3";
  seed_only.grid = "2:0:1:2";
  EXPECT_THROW(sweep::check_spec(seed_only), std::invalid_argument);
  sweep::PoseSpec samples;
  samples.samples = "4";
  samples.seed = "18446744073709551615";  // 2^64 - 1: the seed's whole range
  const sweep::Plan plan(s, samples, false);
  EXPECT_EQ(plan.size(), 4u);
}

}  // namespace
}  // namespace ftforce
