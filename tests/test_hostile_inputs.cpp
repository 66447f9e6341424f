// tests/test_hostile_inputs.cpp — issue 26, "bad days, round two": the inputs a hostile user
// gave `sweep`, `faults` and `solve` that ftforce handled badly (endless inputs, thread counts
// the system cannot give, signals at any moment, values that overflow, echoes of megabytes),
// each run through the real `ftforce` process and checked against what the README promises:
// exit 2 and one line, 128 + the signal and no --output file, a warning, the right number.
// Devices and FIFOs are made in a fresh temporary folder (mknod, mkfifo), never the machine's
// /dev; every signal is sent by the test to its own child. (Sorts after test_bvls.cpp: see
// test_edge_inputs.cpp for why that matters.)
#include "support/child.hpp"
#include "support/cli.hpp"
#include "support/env.hpp"

#include "ftforce/analysis.hpp"
#include "ftforce/robots.hpp"
#include "ftforce/scenario.hpp"
#include "ftforce/simulation.hpp"
#include "ftforce/sweep.hpp"
#include "ftforce/threads.hpp"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace fs = std::filesystem;
using ftforce::test::CliChild;
using ftforce::test::CliEnd;
using ftforce::test::count_lines;
using ftforce::test::describe;
using ftforce::test::expect_cli_error;
using ftforce::test::read_file;
using ftforce::test::run_cli;
using ftforce::test::ScopedEnv;
using namespace std::chrono_literals;

const std::string kCase2 = FTFORCE_SOURCE_DIR "/examples/scenarios/paper_case2.yaml";

// A fresh folder of our own (mkdtemp), removed when the test ends.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "ftforce_hostile_XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] fs::path operator/(const std::string& name) const { return path_ / name; }
  // Every name in the folder (the temporary output files start with '.').
  [[nodiscard]] std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& entry : fs::directory_iterator(path_)) out.push_back(entry.path().filename().string());
    return out;
  }
  [[nodiscard]] bool has_temporary() const {
    for (const std::string& name : names()) {
      if (name.find(".tmp.") != std::string::npos) return true;
    }
    return false;
  }

 private:
  fs::path path_;
};

void write(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const std::string& s : v) out += s + " ";
  return out;
}

// A character device in `dir` (we run as root in CI): false with the reason when refused.
bool make_char_device(const fs::path& path, unsigned major, unsigned minor, std::string& why) {
  if (::mknod(path.c_str(), S_IFCHR | 0666, makedev(major, minor)) != 0) {
    why = std::string("mknod refused: ") + std::strerror(errno);
    return false;
  }
  const int fd = ::open(path.c_str(), O_RDWR);
  if (fd < 0) {
    why = std::string("the device cannot be opened here (nodev mount?): ") + std::strerror(errno);
    return false;
  }
  ::close(fd);
  return true;
}

// The child starts with SIGINT, SIGTERM and SIGHUP blocked and ignored, as the worst parent
// would leave them (a background job of a script ignores SIGINT): a signal sent before
// ftforce has installed its handlers stays pending instead of killing it by default, so that
// "at any moment" is testable from the first instant.
void blocked_and_ignored() {
  sigset_t set;
  sigemptyset(&set);
  for (const int s : {SIGINT, SIGTERM, SIGHUP}) {
    sigaddset(&set, s);
    ::signal(s, SIG_IGN);
  }
  ::sigprocmask(SIG_BLOCK, &set, nullptr);
}

// Waits until `dir` holds the sweep's temporary output file with rows in it (past the
// header: the sweep's loop is running).
bool wait_for_rows(const TempDir& dir, std::chrono::seconds limit = 30s) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < deadline) {
    for (const std::string& name : dir.names()) {
      std::error_code ec;
      if (name.find(".tmp.") != std::string::npos && fs::file_size(dir / name, ec) > 4096 && !ec) return true;
    }
    std::this_thread::sleep_for(5ms);
  }
  return false;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::vector<std::string> cells_of(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    out.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

// ---- row 2: one input cap, --path included ---------------------------------------------------

TEST(HostileInput, PathFromAnEndlessDeviceIsRefusedWithinTheCapAndLittleMemory) {
  if (::geteuid() != 0) GTEST_SKIP() << "making device nodes needs root";
  const TempDir dir;
  std::string why;
  if (!make_char_device(dir / "zero", 1, 5, why)) GTEST_SKIP() << why;
  const std::string out = (dir / "out.csv").string();
  // Under a 1.5 GB address space (not with ASan, which reserves terabytes): it once grew to
  // the limit and then said only "read error".
  CliChild child({"sweep", kCase2, "--path", (dir / "zero").string(), "--output", out}, [] {
#if !defined(FTFORCE_TEST_ASAN)
    const rlimit memory{1500000000ul, 1500000000ul};
    ::setrlimit(RLIMIT_AS, &memory);
#endif
  });
  const CliEnd end = child.wait(60s);
  ASSERT_TRUE(end.exited) << child.err();
  EXPECT_EQ(end.status, 2) << child.err();
  EXPECT_EQ(count_lines(child.err()), 1) << child.err();
  EXPECT_NE(child.err().find("--path '" + (dir / "zero").string() + "': cannot read the file: is larger than the input "
                             "limit of 16 MiB"),
            std::string::npos)
      << child.err();
#if !defined(FTFORCE_TEST_ASAN)
  EXPECT_LT(end.max_rss_kb, 300 * 1024) << "peak resident set " << end.max_rss_kb << " KB";
#endif
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(dir.has_temporary()) << joined(dir.names());
}

TEST(HostileInput, PathFromAnEndlessFifoOfValidRowsStopsAtTheCap) {
  const TempDir dir;
  const fs::path fifo = dir / "rows.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const ScopedEnv cap("FTFORCE_MAX_INPUT_BYTES", "1048576");
  const pid_t writer = ::fork();
  if (writer == 0) {  // a header, then valid rows for ever, until the reader goes away
    ::signal(SIGPIPE, SIG_IGN);
    const int fd = ::open(fifo.c_str(), O_WRONLY);
    const std::string header = "q1,q2,q3,q4,q5,q6\n";
    std::string rows;
    for (int i = 0; i < 1000; ++i) rows += "25,60,10,0,0,0\n";
    if (fd >= 0 && ::write(fd, header.data(), header.size()) > 0) {
      while (::write(fd, rows.data(), rows.size()) > 0) {
      }
    }
    ::_exit(0);
  }
  ASSERT_GT(writer, 0);
  expect_cli_error({"sweep", kCase2, "--path", fifo.string()},
                   {"--path '" + fifo.string() + "': cannot read the file: is larger than the input limit of 1 MiB"});
  ::kill(writer, SIGKILL);
  ::waitpid(writer, nullptr, 0);
}

// ---- row 3: one thread budget ----------------------------------------------------------------

TEST(HostileThreads, TheBudgetIsFourPerCoreAndItsMessageSaysSo) {
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  EXPECT_EQ(ftforce::default_threads(), cores);
  EXPECT_EQ(ftforce::max_threads(), 4 * cores);
  EXPECT_EQ(ftforce::check_threads(ftforce::max_threads(), "--threads"), ftforce::max_threads());
  try {
    (void)ftforce::check_threads(ftforce::max_threads() + 1, "--threads");
    ADD_FAILURE() << "one thread over the budget was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "--threads " + std::to_string(4 * cores + 1) +
                                         " is more than the thread budget of " + std::to_string(4 * cores) +
                                         " (4 per core, " + std::to_string(cores) + (cores == 1 ? " core)" : " cores)"));
  }
  EXPECT_THROW((void)ftforce::check_threads(0, "threads:"), std::invalid_argument);
  // The library refuses too, before any Solver is made or any pose solved.
  const ftforce::Scenario scenario = ftforce::load_scenario_file(kCase2);
  ftforce::analysis::PoseSource poses;
  poses.count = 10;
  std::size_t solved = 0;
  poses.fill = [&](std::size_t, ftforce::JointVector& q, ftforce::JointVector& q_out) {
    ++solved;
    q = scenario.state.q;
    q_out = q;
  };
  ftforce::analysis::SweepOptions options;
  options.threads = ftforce::max_threads() + 1;
  EXPECT_THROW((void)ftforce::analysis::sweep(scenario, scenario.faults, poses, [](const auto&) {}, options),
               std::invalid_argument);
  EXPECT_EQ(solved, 0u);
}

TEST(HostileThreads, FiveHundredThreadsUnderAMemoryLimitIsExitTwoNotAnAbort) {
  const TempDir dir;
  const std::string out = (dir / "F").string();
  // The hook's check: prlimit --as=1000000000 ftforce sweep EX --samples 2000 --threads 500.
  CliChild child({"sweep", kCase2, "--samples", "2000", "--threads", "500", "--output", out}, [] {
#if !defined(FTFORCE_TEST_ASAN)
    const rlimit memory{1000000000ul, 1000000000ul};
    ::setrlimit(RLIMIT_AS, &memory);
#endif
  });
  const CliEnd end = child.wait(60s);
  ASSERT_TRUE(end.exited) << "signal " << end.signal << ": " << child.err();
  EXPECT_EQ(end.status, 2);
  EXPECT_EQ(child.err(), "ftforce: error: --threads 500 is more than the thread budget of " +
                             std::to_string(ftforce::max_threads()) + " (4 per core, " +
                             std::to_string(ftforce::default_threads()) +
                             (ftforce::default_threads() == 1 ? " core)\n" : " cores)\n"));
  EXPECT_TRUE(child.out().empty());
  EXPECT_TRUE(dir.names().empty()) << joined(dir.names());
}

TEST(HostileThreads, AThreadTheSystemWillNotStartIsExitTwoWithNoFileLeft) {
#if defined(FTFORCE_TEST_ASAN)
  GTEST_SKIP() << "AddressSanitizer reserves terabytes of address space: no RLIMIT_AS here";
#else
  const TempDir dir;
  const std::string out = (dir / "out.csv").string();
  // Thread stacks of 1 GB (glibc takes RLIMIT_STACK as their size) in 2.5 GB of address space:
  // at most two workers start, whatever the machine. It aborted ("terminate called without an
  // active exception", exit 134) and left .out.csv.tmp.PID.0.
  const std::string threads = std::to_string(ftforce::max_threads());
  CliChild child({"sweep", kCase2, "--samples", "20000", "--threads", threads, "--output", out}, [] {
    const rlimit stack{1ul << 30, 1ul << 30};
    const rlimit memory{2500000000ul, 2500000000ul};
    ::setrlimit(RLIMIT_STACK, &stack);
    ::setrlimit(RLIMIT_AS, &memory);
  });
  const CliEnd end = child.wait(60s);
  ASSERT_TRUE(end.exited) << "signal " << end.signal << ": " << child.err();
  EXPECT_EQ(end.status, 2) << child.err();
  EXPECT_EQ(count_lines(child.err()), 1) << child.err();
  EXPECT_EQ(child.err().rfind("ftforce: error: cannot start more than ", 0), 0u) << child.err();
  EXPECT_NE(child.err().find(" of " + std::to_string(ftforce::max_threads() - 1) + " worker threads: "),
            std::string::npos)
      << child.err();
  EXPECT_NE(child.err().find("(try fewer threads"), std::string::npos) << child.err();
  EXPECT_TRUE(child.out().empty());
  EXPECT_TRUE(dir.names().empty()) << joined(dir.names());
#endif
}

// ---- rows 5, 6: INT, TERM and HUP at any moment ---------------------------------------------

struct SignalCase {
  int signal;
  int status;
  const char* words;
};
const SignalCase kSignals[] = {{SIGINT, 130, "interrupted (SIGINT)"},
                               {SIGTERM, 143, "terminated (SIGTERM)"},
                               {SIGHUP, 129, "hung up (SIGHUP)"}};

// `args` started, the signal sent `delay` after the start (0: before exec, pending), and the
// end checked: 128 + the signal, one line naming it, no output file, no temporary file.
void expect_stopped(const std::vector<std::string>& args, const TempDir& dir, const fs::path& out,
                    const SignalCase& signal, std::chrono::milliseconds delay) {
  const std::string what = joined(args) + "; signal " + std::to_string(signal.signal) + " after " +
                           std::to_string(delay.count()) + " ms";
  CliChild child(args, [&] {
    blocked_and_ignored();
    if (delay.count() == 0) ::raise(signal.signal);  // pending across exec
  });
  std::this_thread::sleep_for(delay);
  ASSERT_TRUE(child.signal(signal.signal)) << what;
  const CliEnd end = child.wait(20s);
  ASSERT_FALSE(end.timed_out) << what << ": did not stop within 20 s";
  ASSERT_TRUE(end.exited) << what << ": killed by signal " << end.signal;
  EXPECT_EQ(end.status, signal.status) << what << ": " << child.err();
  EXPECT_EQ(count_lines(child.err()), 1) << what << ": " << child.err();
  EXPECT_EQ(child.err().rfind(std::string("ftforce: ") + signal.words, 0), 0u) << what << ": " << child.err();
  EXPECT_FALSE(fs::exists(out)) << what;
  EXPECT_FALSE(dir.has_temporary()) << what << ": " << joined(dir.names());
}

TEST(HostileSignals, SigintAtAnyMomentOfASweepIsExit130AndNoFile) {
  const TempDir dir;
  const fs::path out = dir / "F";
  // The hook's check: SIGINT 5 ms after starting a sweep of a 50-million-pose grid. Here from
  // before exec to well into the loop; it was swallowed before the loop (the sweep ran on,
  // wrote --output and exited 0) when the parent ignored SIGINT.
  const std::vector<std::string> args = {"sweep", kCase2, "--grid", "2:0:1:50000000", "--output", out.string()};
  for (const auto delay : {0ms, 1ms, 2ms, 3ms, 5ms, 8ms, 13ms, 21ms, 50ms, 200ms}) {
    expect_stopped(args, dir, out, kSignals[0], delay);
  }
}

TEST(HostileSignals, TermAndHupDuringASweepRemoveTheTemporaryFile) {
  for (const SignalCase& signal : kSignals) {
    const TempDir dir;
    const fs::path out = dir / "out.csv";
    const std::vector<std::string> args = {"sweep", kCase2, "--grid", "2:0:1:1000000000", "--output", out.string()};
    // Once it is writing rows (it left .out.csv.tmp.PID.0, 16-33 MB, on TERM and HUP) ...
    {
      CliChild child(args);
      ASSERT_TRUE(wait_for_rows(dir)) << "the sweep never started writing rows";
      ASSERT_TRUE(child.signal(signal.signal));
      const CliEnd end = child.wait(20s);
      ASSERT_TRUE(end.exited) << "killed by signal " << end.signal;
      EXPECT_EQ(end.status, signal.status) << child.err();
      EXPECT_NE(child.err().find(std::string(signal.words) + " after "), std::string::npos) << child.err();
      EXPECT_NE(child.err().find(" of 1000000000 poses; no output file written"), std::string::npos) << child.err();
      EXPECT_FALSE(fs::exists(out));
      EXPECT_FALSE(dir.has_temporary()) << joined(dir.names());
    }
    // ... and before it started.
    expect_stopped(args, dir, out, signal, 0ms);
  }
}

TEST(HostileSignals, SigintDuringFaultsAndSolveIsExit130AndNoFile) {
  const TempDir dir;
  const fs::path out = dir / "out.json";
  // Every fault set of up to 7 locked joints of the Panda: longer than a few milliseconds.
  write(dir / "panda.yaml",
        "robot: panda\nangle_unit: deg\nq: [15, 10, -10, -120, 10, 130, 50]\n"
        "task: {frame: tool, components: [fx, fy, fz, mx, my, mz], joints: [1, 2, 3, 4, 5, 6, 7]}\n"
        "manipulator: {force: [10, 0, 5, 0, 1, 0]}\nhuman: {force: [0, 0, 0, 0, 0, 0], limit: none}\n"
        "faults: all\n");
  const std::vector<std::vector<std::string>> commands = {
      {"faults", (dir / "panda.yaml").string(), "--up-to", "7", "--format", "json", "--output", out.string()},
      {"solve", kCase2, "--format", "json", "--output", out.string()}};
  for (const auto& args : commands) {
    // Pending before exec: always stopped ("faults swallowed one sent 10 ms in").
    expect_stopped(args, dir, out, kSignals[0], 0ms);
    // Later: stopped, or too late to stop anything: then a complete file and the normal exit.
    for (const auto delay : {1ms, 3ms, 10ms}) {
      CliChild child(args, blocked_and_ignored);
      std::this_thread::sleep_for(delay);
      ASSERT_TRUE(child.signal(SIGINT));
      const CliEnd end = child.wait(60s);
      ASSERT_TRUE(end.exited) << "killed by signal " << end.signal;
      if (end.status == 130) {
        EXPECT_FALSE(fs::exists(out)) << joined(args);
      } else {
        EXPECT_EQ(end.status, 0) << child.err();
        ASSERT_TRUE(fs::exists(out)) << joined(args);
        const std::string text = read_file(out);
        EXPECT_EQ(text.substr(text.size() - 2), "}\n") << "an incomplete document";
        fs::remove(out);
      }
      EXPECT_FALSE(dir.has_temporary()) << joined(dir.names());
    }
  }
}

TEST(HostileSignals, AnOutputFifoWithoutAReaderSaysSoAndSigintEndsTheWait) {
  const TempDir dir;
  const fs::path fifo = dir / "out.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  {
    CliChild child({"solve", kCase2, "--format", "json", "--output", fifo.string()});
    const auto deadline = std::chrono::steady_clock::now() + 20s;
    while (child.err().find("waiting for a reader") == std::string::npos && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(5ms);
    }
    EXPECT_EQ(child.err(), "ftforce: waiting for a reader of the FIFO '" + fifo.string() + "'\n");
    ASSERT_TRUE(child.signal(SIGINT));
    const CliEnd end = child.wait(20s);
    ASSERT_TRUE(end.exited) << "killed by signal " << end.signal;
    EXPECT_EQ(end.status, 130);
    EXPECT_NE(child.err().find("ftforce: interrupted (SIGINT)"), std::string::npos) << child.err();
  }
  // With a reader, the document arrives whole through the FIFO, which stays a FIFO.
  CliChild child({"solve", kCase2, "--format", "json", "--output", fifo.string()});
  const int fd = ::open(fifo.c_str(), O_RDONLY);
  ASSERT_GE(fd, 0);
  std::string text;
  char buffer[4096];
  for (ssize_t got = 0; (got = ::read(fd, buffer, sizeof buffer)) > 0;) text.append(buffer, static_cast<std::size_t>(got));
  ::close(fd);
  const CliEnd end = child.wait(20s);
  EXPECT_TRUE(end.exited && end.status == 0) << child.err();
  EXPECT_EQ(text, run_cli({"solve", kCase2, "--format", "json"}).out);
  struct stat info {};
  ASSERT_EQ(::stat(fifo.c_str(), &info), 0);
  EXPECT_TRUE(S_ISFIFO(info.st_mode));
}

// ---- row 7 and issue 20 item 5: grid values ----------------------------------------------------

// The q2 column of `ftforce sweep paper_case2 --grid GRID` (CSV text), and the rows.
std::vector<std::string> q2_column(const std::string& grid, std::vector<std::string>* rows = nullptr) {
  const ftforce::test::CliRun run = run_cli({"sweep", kCase2, "--grid", grid});
  EXPECT_EQ(run.status, 0) << run.err;
  std::vector<std::string> lines = lines_of(run.out);
  std::vector<std::string> q2;
  for (std::size_t i = 1; i < lines.size(); ++i) q2.push_back(cells_of(lines[i]).at(2));
  if (rows != nullptr) *rows = lines;
  return q2;
}

TEST(HostileGrid, ValuesAreWhatAPersonWritesAndAnOverflowingSpanStaysFinite) {
  // 0:0.3:4 printed 0.09999999999999999 and 0.19999999999999998.
  EXPECT_EQ(q2_column("2:0:0.3:4"), (std::vector<std::string>{"0", "0.1", "0.2", "0.3"}));
  EXPECT_EQ(q2_column("2:0:30:3"), (std::vector<std::string>{"0", "15", "30"}));
  EXPECT_EQ(q2_column("2:10:-10:5"), (std::vector<std::string>{"10", "5", "0", "-5", "-10"}));
  // TO - FROM overflowed: q printed nan, inf, inf, inf and the rows were invalid_input.
  std::vector<std::string> rows;
  EXPECT_EQ(q2_column("2:-1.7e308:1.7e308:5", &rows),
            (std::vector<std::string>{"-1.7e+308", "-8.5e+307", "0", "8.5e+307", "1.7e+308"}));
  for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_EQ(cells_of(rows[i]).at(8), "ok") << rows[i];
  // The rounding never merges values a grid over the 16th digit keeps apart.
  const std::vector<ftforce::analysis::GridAxis> fine = {{1, 1.0, 1.000000000000001, 3}};
  const double middle = ftforce::analysis::grid_value(fine, 0, 1);
  EXPECT_GT(middle, 1.0);
  EXPECT_LT(middle, 1.000000000000001);
}

TEST(HostileGrid, ARowRerunsFromItsOwnText) {
  // The pose solved is the value printed: the rows' q columns as a --path give the same rows.
  const TempDir dir;
  std::vector<std::string> rows;
  (void)q2_column("2:0:0.3:4,3:-10:17.7:7", &rows);
  std::string path = "q1,q2,q3,q4,q5,q6\n";
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const std::vector<std::string> cells = cells_of(rows[i]);
    for (int j = 1; j <= 6; ++j) path += cells.at(static_cast<std::size_t>(j)) + (j < 6 ? "," : "\n");
  }
  write(dir / "path.csv", path);
  const ftforce::test::CliRun again = run_cli({"sweep", kCase2, "--path", (dir / "path.csv").string()});
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(again.out, [&] {
    std::string text;
    for (const std::string& r : rows) text += r + "\n";
    return text;
  }());
}

TEST(HostileGrid, JointsTheGridDoesNotMoveAreAsTheFileWroteThem) {
  // iiwa14_two_locked writes q: [10, 35, -15, -70, 20, 55, -30] deg; the columns the grid does
  // not move printed the radians divided back: q3 -14.999999999999998, q7 -29.999999999999996.
  const std::string file = FTFORCE_SOURCE_DIR "/examples/scenarios/iiwa14_two_locked.yaml";
  const ftforce::test::CliRun run = run_cli({"sweep", file, "--grid", "2:0:30:3"});
  ASSERT_EQ(run.status, 0) << run.err;
  const std::vector<std::string> lines = lines_of(run.out);
  ASSERT_EQ(lines.size(), 4u) << run.out;
  const std::vector<std::string> written = {"10", "", "-15", "-70", "20", "55", "-30"};
  std::string path = "q1,q2,q3,q4,q5,q6,q7\n";
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> cells = cells_of(lines[i]);
    for (std::size_t j = 0; j < written.size(); ++j) {
      if (j != 1) {
        EXPECT_EQ(cells.at(j + 1), written[j]) << lines[i];
      }
      path += cells.at(j + 1) + (j + 1 < written.size() ? "," : "\n");
    }
  }
  // The pose solved is the one printed: the rows as a --path give the same rows.
  const TempDir dir;
  write(dir / "path.csv", path);
  const ftforce::test::CliRun again = run_cli({"sweep", file, "--path", (dir / "path.csv").string()});
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(again.out, run.out);
}

// ---- rows 10, 14, 15, 16: messages ----------------------------------------------------------------

TEST(HostileMessages, PathHeadersAndCellsAreCutAndEscaped) {
  const TempDir dir;
  // A 5 MB header was echoed whole on one stderr line.
  write(dir / "big.csv", std::string(5000000, 'q') + "\n1,2\n");
  const ftforce::test::CliRun big = run_cli({"sweep", kCase2, "--path", (dir / "big.csv").string()});
  EXPECT_EQ(big.status, 2);
  EXPECT_EQ(count_lines(big.err), 1);
  EXPECT_LT(big.err.size(), 400u) << big.err.substr(0, 400);
  EXPECT_NE(big.err.find("(5000000 bytes)"), std::string::npos) << big.err.substr(0, 400);
  // ESC and BEL from a cell reached the terminal raw; a NUL cut the message short.
  write(dir / "esc.csv", std::string("q1,q2,q3,q4,q5,q6\n1,2,\x1b[31mred\x07,4,5,6\n"));
  expect_cli_error({"sweep", kCase2, "--path", (dir / "esc.csv").string()}, {"q3 '\\x1b[31mred\\x07' is not a number"});
  const ftforce::test::CliRun esc = run_cli({"sweep", kCase2, "--path", (dir / "esc.csv").string()});
  EXPECT_EQ(esc.err.find('\x1b'), std::string::npos);
  EXPECT_EQ(esc.err.find('\x07'), std::string::npos);
  static constexpr char kNulCell[] = "q1,q2,q3,q4,q5,q6\n1,2,ab\0cd,4,5,6\n";
  write(dir / "nul.csv", std::string(kNulCell, sizeof kNulCell - 1));  // the NUL kept, not the terminator
  expect_cli_error({"sweep", kCase2, "--path", (dir / "nul.csv").string()}, {"q3 'ab\\x00cd' is not a number"});
  // A cell of 200 escapes shows at most 80 characters of them.
  std::string escapes;
  for (int i = 0; i < 200; ++i) escapes += '\x1b';
  write(dir / "many.csv", "q1,q2,q3,q4,q5,q6\n1,2," + escapes + ",4,5,6\n");
  const ftforce::test::CliRun many = run_cli({"sweep", kCase2, "--path", (dir / "many.csv").string()});
  const std::size_t open = many.err.find("q3 '"), close = many.err.find("...'", open);
  ASSERT_NE(close, std::string::npos) << many.err;
  EXPECT_LE(close - open - 4, 80u) << many.err;
  EXPECT_NE(many.err.find("(200 bytes)"), std::string::npos) << many.err;
}

TEST(HostileMessages, LongOptionValuesAreCutToOneShortLine) {
  const std::string value(100000, '7');  // a 100 KB argument (the kernel's limit is 128 KB)
  const std::string weird = std::string(60, 'x') + "\x1b\x07" + std::string(100, 'y');
  const std::vector<std::vector<std::string>> commands = {
      {"sweep", kCase2, "--grid", value},
      {"sweep", kCase2, "--grid", "2:0:1:" + value},
      {"sweep", kCase2, "--samples", value},
      {"sweep", kCase2, "--samples", "3", "--seed", value},
      {"sweep", kCase2, "--samples", "3", "--threads", value},
      {"sweep", kCase2, "--samples", "3", "--threads", weird},
      {"faults", kCase2, "--up-to", value},
      {"solve", kCase2, "--format", value},
      {"solve", kCase2, value},
      {"kinematics", "--robot", "puma560", "--q", value},
      {value}};
  for (const auto& args : commands) {
    const ftforce::test::CliRun run = run_cli(args);
    EXPECT_EQ(run.status, 2) << run.err.substr(0, 300);
    EXPECT_EQ(count_lines(run.err), 1) << run.err.substr(0, 300);
    EXPECT_LT(run.err.size(), 400u) << run.err.substr(0, 400);
    EXPECT_EQ(run.err.find('\x1b'), std::string::npos) << run.err.substr(0, 400);
  }
}

TEST(HostileMessages, CommandLineMistakesAreFtforcesOwnOneLiners) {
  // CLI11's words were: "--threads: Value 0 not in range 0.000000 to 1797...(309 digits)",
  // "Could not convert: --up-to = 1.5", "The following argument was not expected: extra".
  const std::string budget = std::to_string(ftforce::max_threads());
  const struct {
    std::vector<std::string> args;
    std::string message;
  } cases[] = {
      {{"sweep", kCase2, "--samples", "3", "--threads", "0"}, "--threads '0' is not a whole number >= 1"},
      {{"sweep", kCase2, "--samples", "3", "--threads", "-4"}, "--threads '-4' is not a whole number >= 1"},
      {{"sweep", kCase2, "--samples", "3", "--threads", "two"}, "--threads 'two' is not a whole number >= 1"},
      {{"sweep", kCase2, "--samples", "3", "--threads", "100000"},
       "--threads 100000 is more than the thread budget of " + budget},
      {{"sweep", kCase2, "--samples", "3", "--threads"}, "--threads needs a value (T)"},
      {{"faults", kCase2, "--up-to", "1.5"}, "--up-to '1.5' is not a whole number >= 1"},
      {{"faults", kCase2, "--up-to", "9"}, "--up-to: up_to 9 is out of range 1..3 (the task has 3 joints)"},
      {{"sweep", kCase2, "--grid", "2:0:1:2", "--grid", "2:0:1:3"}, "--grid is given more than once"},
      {{"solve", kCase2, "--strict=maybe"}, "--strict is a flag: give it without a value"},
      {{"solve", kCase2, "extra"}, "unexpected argument 'extra' (see ftforce solve --help)"},
      {{"solve", kCase2, "--bogus"}, "unknown option '--bogus' (see ftforce solve --help)"},
      {{"solve"}, "scenario is required (see ftforce solve --help)"},
      {{"solve", kCase2, "--format", "xml"}, "--format: 'xml' is not one of: table, json, csv"},
      {{"paper", "--prefer", "x"}, "--prefer: 'x' is not one of: robot, human"},
      {{"kinematics", "--robot", "puma560", "--urdf", "x", "--q", "0"}, "give --robot or --urdf, not both"},
      {{"kinematics", "--base", "x", "--q", "0"}, "--base needs --urdf"},
      {{"--version", "extra"}, "--version takes no other argument; got 'extra'"},
  };
  for (const auto& c : cases) {
    const ftforce::test::CliRun run = run_cli(c.args);
    EXPECT_EQ(run.status, 2) << describe(c.args, run);
    EXPECT_TRUE(run.out.empty()) << describe(c.args, run);
    EXPECT_EQ(run.err.rfind("ftforce: error: " + c.message, 0), 0u) << describe(c.args, run);
    EXPECT_EQ(count_lines(run.err), 1) << describe(c.args, run);
    for (const char* cli11 : {"Value ", "not in range", "Could not convert", "The following argument", "required but"}) {
      EXPECT_EQ(run.err.find(cli11), std::string::npos) << describe(c.args, run);
    }
  }
}

TEST(HostileMessages, ByteOrderMarkRepeatedColumnsAndPosesOutsideTheLimits) {
  const TempDir dir;
  // A path CSV with a BOM was refused with a header that looked right.
  write(dir / "bom.csv", "\xEF\xBB\xBFq1,q2,q3,q4,q5,q6\n25,60,10,0,0,0\n");
  write(dir / "plain.csv", "q1,q2,q3,q4,q5,q6\n25,60,10,0,0,0\n");
  const ftforce::test::CliRun bom = run_cli({"sweep", kCase2, "--path", (dir / "bom.csv").string()});
  EXPECT_EQ(bom.status, 0) << bom.err;
  EXPECT_EQ(bom.out, run_cli({"sweep", kCase2, "--path", (dir / "plain.csv").string()}).out);
  // t,t,...: a confusing message.
  write(dir / "tt.csv", "t,t,q1,q2,q3,q4,q5\n1,2,3,4,5,6,7\n");
  expect_cli_error({"sweep", kCase2, "--path", (dir / "tt.csv").string()},
                   {"tt.csv:1: column 2 't' repeats column 1; the header must be 't,q1,q2,q3,q4,q5,q6'"});
  write(dir / "short.csv", "q1,q2,q3\n1,2,3\n");
  expect_cli_error({"sweep", kCase2, "--path", (dir / "short.csv").string()}, {"got 3 columns (no 'q4')"});
  write(dir / "swapped.csv", "q2,q1,q3,q4,q5,q6\n1,2,3,4,5,6\n");
  expect_cli_error({"sweep", kCase2, "--path", (dir / "swapped.csv").string()}, {"column 1 is 'q2', expected 'q1'"});
  // Poses outside the joint limits were used silently (solve warns): a warning, the rows kept.
  const ftforce::Scenario scenario = ftforce::load_scenario_file(kCase2);
  const double q2_max = scenario.chain.joint(1).q_max * 180.0 / std::numbers::pi;
  const ftforce::test::CliRun grid = run_cli({"sweep", kCase2, "--grid", "2:0:300:4"});
  EXPECT_EQ(grid.status, 0);
  EXPECT_EQ(grid.err.rfind("ftforce: warning: --grid entry 1: joint 2 from 0 to 300 deg leaves its range [", 0), 0u)
      << grid.err;
  EXPECT_EQ(count_lines(grid.out), 5);
  EXPECT_GT(300.0, q2_max);
  write(dir / "outside.csv", "q1,q2,q3,q4,q5,q6\n25,60,10,0,0,0\n25,300,10,0,0,0\n25,310,10,0,0,0\n");
  const ftforce::test::CliRun path = run_cli({"sweep", kCase2, "--path", (dir / "outside.csv").string()});
  EXPECT_EQ(path.status, 0);
  EXPECT_NE(path.err.find("2 of 3 poses leave the joint limits (first: line 3: q2 = 300 deg outside ["),
            std::string::npos)
      << path.err;
  EXPECT_EQ(count_lines(path.out), 4);
  // Inside the limits: no warning.
  EXPECT_TRUE(run_cli({"sweep", kCase2, "--grid", "2:40:80:3"}).err.empty());
}

TEST(HostileMessages, VersionAndHelpToAFullDeviceAreErrors) {
  if (::geteuid() != 0) GTEST_SKIP() << "making device nodes needs root";
  const TempDir dir;
  std::string why;
  const fs::path full = dir / "full";
  if (!make_char_device(full, 1, 7, why)) GTEST_SKIP() << why;
  for (const std::vector<std::string>& args : {std::vector<std::string>{"--version"}, {"--help"}, {"sweep", "--help"}}) {
    CliChild child(args, [&] {
      const int fd = ::open(full.c_str(), O_WRONLY);
      if (fd >= 0) ::dup2(fd, 1);
    });
    const CliEnd end = child.wait(20s);
    ASSERT_TRUE(end.exited);
    EXPECT_EQ(end.status, 2) << joined(args);  // it exited 0
    EXPECT_EQ(child.err(), "ftforce: error: cannot write to standard output: No space left on device\n") << joined(args);
  }
  const ftforce::test::CliRun ok = run_cli({"--version"});
  EXPECT_EQ(ok.status, 0);
  EXPECT_EQ(ok.out.rfind("ftforce ", 0), 0u);
}

TEST(HostileMessages, ASweepWithFailedRowsExitsZeroItsRowsSayingSo) {
  // The README's exit-status table: a sweep's rows carry each pose's status; failed answers
  // are rows (status and *_failed), and the exit status stays 0 (3 is for solve and faults).
  const TempDir dir;
  std::string text = read_file(kCase2);
  text.replace(text.find("limit: [20, 20, 20]"), 19, "limit: [4, 20, 20]");  // the human's fx = 5 is beyond 4
  write(dir / "tight.yaml", text);
  const ftforce::test::CliRun run = run_cli({"sweep", (dir / "tight.yaml").string(), "--grid", "2:0:120:13",
                                             "--per-fault"});
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("infeasible_before_fault"), std::string::npos);
}

TEST(HostileMessages, SimulateOfAStateInfeasibleBeforeTheFaultSaysWhy) {
  if (!ftforce::sim::available()) GTEST_SKIP() << "built without MuJoCo (FTFORCE_WITH_MUJOCO=OFF)";
  // The human's fy = 10 N beyond a limit of 8 N: it printed only "infeasible_before_fault".
  const TempDir dir;
  std::string text = read_file(FTFORCE_SOURCE_DIR "/examples/scenarios/simulate_case2.yaml");
  text.replace(text.find("limit: [20, 20, 20]"), 19, "limit: [20, 8, 20]");
  write(dir / "case.yaml", text);
  expect_cli_error({"simulate", (dir / "case.yaml").string(), "--summary"},
                   {"simulation: the static solve at the start fails: infeasible_before_fault: the pre-fault human "
                    "force fy = 10 N is outside its limit [-8, 8]"});
}

}  // namespace
