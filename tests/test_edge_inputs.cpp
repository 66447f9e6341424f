// tests/test_edge_inputs.cpp — issue 13, "bad days": the bad and edge inputs a user tried that
// ftforce handled badly, each checked against an independent reference (the file system's
// own view of a path, Eigen's JacobiSVD, the CMake project version, the library's model data).
// Devices and FIFOs are made in a fresh temporary folder (mkdtemp), never the machine's /dev.
// The file name sorts after test_bvls.cpp on purpose: that file instantiates Eigen's
// allocation functions with the EIGEN_RUNTIME_NO_MALLOC guard, and the linker keeps the first
// definition it sees; a file before it that allocates a dynamic Eigen matrix would win and
// disarm BvlsRealTime.EigenRuntimeNoMallocGuard.
#include "support/cli.hpp"
#include "support/env.hpp"

#include "counting_heap.hpp"  // the counters only (the replacements live in test_bvls.cpp)
#include "ftforce/input.hpp"
#include "ftforce/kinematics.hpp"
#include "ftforce/number.hpp"
#include "ftforce/report.hpp"
#include "ftforce/robots.hpp"
#include "ftforce/scenario.hpp"
#include "ftforce/solver.hpp"
#include "ftforce/urdf.hpp"

#include <Eigen/SVD>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
// Ordered, as the program writes it: strategies in the order they ran.
using json = nlohmann::ordered_json;
using ftforce::test::CliRun;
using ftforce::test::count_lines;
using ftforce::test::describe;
using ftforce::test::expect_cli_error;
using ftforce::test::read_file;
using ftforce::test::run_cli;

// A fresh folder of our own (mkdtemp), removed when the test ends.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "ftforce_bad_days_XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const fs::path& path() const { return path_; }
  [[nodiscard]] fs::path operator/(const std::string& name) const { return path_ / name; }

 private:
  fs::path path_;
};

void write(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

using ftforce::test::ScopedEnv;

const std::vector<std::string> kKinematics = {"kinematics", "--robot", "planar3", "--q", "0.1,0.2,0.3",
                                              "--format", "json"};

std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

// A character device made in `dir` (root only): false when mknod or opening it is refused
// (no CAP_MKNOD, a nodev mount), so the caller can skip with the reason.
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

// ---- 1. --output: devices, FIFOs, symlinks, modes ------------------------------------------

TEST(BadDaysOutput, FifoIsWrittenAsItIsNotReplaced) {
  const TempDir dir;
  const fs::path fifo = dir / "out.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
  // A reader first (non-blocking open), so the CLI's open for writing does not wait.
  const int reader = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(reader, 0);
  const CliRun run = run_cli(with(kKinematics, {"--output", fifo.string()}));
  EXPECT_EQ(run.status, 0) << describe(kKinematics, run);
  std::string got;
  char buffer[4096];
  for (ssize_t n; (n = ::read(reader, buffer, sizeof buffer)) > 0;) got.append(buffer, static_cast<std::size_t>(n));
  ::close(reader);
  EXPECT_EQ(got, run_cli(kKinematics).out);
  struct stat info {};
  ASSERT_EQ(::lstat(fifo.c_str(), &info), 0);
  EXPECT_TRUE(S_ISFIFO(info.st_mode)) << "the FIFO was replaced by a regular file";
}

TEST(BadDaysOutput, CharacterDevicesAreWrittenAndTheirErrorsReported) {
  if (::geteuid() != 0) GTEST_SKIP() << "making device nodes needs root";
  const TempDir dir;
  std::string why;
  const fs::path null_device = dir / "null", full_device = dir / "full";
  if (!make_char_device(null_device, 1, 3, why) || !make_char_device(full_device, 1, 7, why)) GTEST_SKIP() << why;
  const CliRun to_null = run_cli(with(kKinematics, {"--output", null_device.string()}));
  EXPECT_EQ(to_null.status, 0) << to_null.err;
  struct stat info {};
  ASSERT_EQ(::lstat(null_device.c_str(), &info), 0);
  EXPECT_TRUE(S_ISCHR(info.st_mode)) << "the device was replaced by a regular file";
  // The "full" device refuses every write with ENOSPC: that is an error, not exit 0.
  expect_cli_error(with(kKinematics, {"--output", full_device.string()}),
                   {full_device.string(), std::strerror(ENOSPC)});
  ASSERT_EQ(::lstat(full_device.c_str(), &info), 0);
  EXPECT_TRUE(S_ISCHR(info.st_mode));
}

// `sweep` streams its rows through the same output as every other command: a device is
// written in place, its errors are reported, and a symlink stays a link.
TEST(BadDaysOutput, SweepWritesThroughTheSameOutputRules) {
  const TempDir dir;
  const std::vector<std::string> sweep = {"sweep", std::string(FTFORCE_SOURCE_DIR) + "/examples/scenarios/paper_case2.yaml",
                                          "--grid", "2:40:80:3", "--threads", "2"};
  const std::string expected = run_cli(sweep).out;
  ASSERT_NE(expected.find("\n2,"), std::string::npos) << expected;
  write(dir / "target.csv", "old");
  fs::create_symlink("target.csv", dir / "link.csv");
  const CliRun to_link = run_cli(with(sweep, {"--output", (dir / "link.csv").string()}));
  EXPECT_EQ(to_link.status, 0) << to_link.err;
  EXPECT_TRUE(fs::is_symlink(dir / "link.csv"));
  EXPECT_EQ(read_file(dir / "target.csv"), expected);
  if (::geteuid() != 0) GTEST_SKIP() << "making device nodes needs root";
  std::string why;
  const fs::path null_device = dir / "null", full_device = dir / "full";
  if (!make_char_device(null_device, 1, 3, why) || !make_char_device(full_device, 1, 7, why)) GTEST_SKIP() << why;
  EXPECT_EQ(run_cli(with(sweep, {"--output", null_device.string()})).status, 0);
  struct stat info {};
  ASSERT_EQ(::lstat(null_device.c_str(), &info), 0);
  EXPECT_TRUE(S_ISCHR(info.st_mode)) << "the device was replaced by a regular file";
  expect_cli_error(with(sweep, {"--output", full_device.string()}), {full_device.string(), std::strerror(ENOSPC)});
  ASSERT_EQ(::lstat(full_device.c_str(), &info), 0);
  EXPECT_TRUE(S_ISCHR(info.st_mode));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 4);  // no temporary left
}

TEST(BadDaysOutput, SymlinkIsFollowedAndItsTargetReplacedTheLinkStays) {
  const TempDir dir;
  const std::string expected = run_cli(kKinematics).out;
  write(dir / "target.json", "old");
  fs::create_symlink("target.json", dir / "link.json");  // relative, as users write them
  fs::create_symlink("new.json", dir / "dangling.json");
  for (const char* name : {"link.json", "dangling.json"}) {
    const CliRun run = run_cli(with(kKinematics, {"--output", (dir / name).string()}));
    EXPECT_EQ(run.status, 0) << run.err;
    EXPECT_TRUE(fs::is_symlink(dir / name)) << name << " is no longer a link";
  }
  EXPECT_EQ(read_file(dir / "target.json"), expected);
  EXPECT_EQ(read_file(dir / "new.json"), expected);
  // Nothing else was left behind (no temporary files).
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 4);
}

TEST(BadDaysOutput, ExistingFileKeepsItsModeAndOwner) {
  const TempDir dir;
  const fs::path file = dir / "out.json";
  write(file, "old");
  ASSERT_EQ(::chmod(file.c_str(), 0640), 0);  // the umask (022) would give 0644 to a new file
  const bool root = ::geteuid() == 0;
  if (root) {
    ASSERT_EQ(::chown(file.c_str(), 12345, 23456), 0);
  }
  const CliRun run = run_cli(with(kKinematics, {"--output", file.string()}));
  ASSERT_EQ(run.status, 0) << run.err;
  struct stat info {};
  ASSERT_EQ(::stat(file.c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 07777, 0640u);
  if (root) {
    EXPECT_EQ(info.st_uid, 12345u);
    EXPECT_EQ(info.st_gid, 23456u);
  }
  EXPECT_EQ(read_file(file), run_cli(kKinematics).out);
}

TEST(BadDaysOutput, EmptyOutputIsAnErrorAndDashIsStandardOutput) {
  expect_cli_error(with(kKinematics, {"--output", ""}), {"--output", "empty"});
  expect_cli_error({"solve", FTFORCE_SOURCE_DIR "/examples/scenarios/paper_case2.yaml", "--output", ""},
                   {"--output", "empty"});
  const CliRun dash = run_cli(with(kKinematics, {"--output", "-"}));
  EXPECT_EQ(dash.status, 0) << dash.err;
  EXPECT_EQ(dash.out, run_cli(kKinematics).out);
  EXPECT_FALSE(fs::exists("-"));
}

// ---- 2. input files: a size cap ------------------------------------------------------------

TEST(BadDaysInput, AFileLargerThanTheCapIsRefusedInOneLine) {
  const TempDir dir;
  const fs::path big = dir / "big.yaml";
  write(big, std::string(3000, '#'));
  const ScopedEnv cap("FTFORCE_MAX_INPUT_BYTES", "2048");
  expect_cli_error({"solve", big.string()}, {big.string(), "larger than the input limit of 2 KiB"});
  expect_cli_error({"kinematics", "--urdf", big.string(), "--q", "0"}, {big.string(), "larger than the input limit"});
  EXPECT_THROW((void)ftforce::read_input_file(big.string()), ftforce::InputError);
  write(big, std::string(2048, '#'));  // at the cap: read
  EXPECT_EQ(ftforce::read_input_file(big.string()).size(), 2048u);
}

TEST(BadDaysInput, TheCapIsSixteenMebibytesUnlessSetAndABadSettingIsAnError) {
  ::unsetenv("FTFORCE_MAX_INPUT_BYTES");
  EXPECT_EQ(ftforce::max_input_bytes(), std::size_t{16} << 20);
  const ScopedEnv cap("FTFORCE_MAX_INPUT_BYTES", "12k");
  EXPECT_THROW((void)ftforce::max_input_bytes(), std::invalid_argument);
  expect_cli_error({"solve", FTFORCE_SOURCE_DIR "/examples/scenarios/paper_case2.yaml"},
                   {"FTFORCE_MAX_INPUT_BYTES", "12k"});
}

// A child that writes zeros into `fifo` until the reader goes away.
pid_t endless_writer(const fs::path& fifo) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::signal(SIGPIPE, SIG_IGN);
    const int fd = ::open(fifo.c_str(), O_WRONLY);
    static const char zeros[65536] = {};
    while (fd >= 0 && ::write(fd, zeros, sizeof zeros) > 0) {
    }
    ::_exit(0);
  }
  return pid;
}

TEST(BadDaysInput, AnEndlessFifoIsReadUnderTheCapForScenariosAndUrdf) {
  const TempDir dir;
  const fs::path fifo = dir / "in.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const ScopedEnv cap("FTFORCE_MAX_INPUT_BYTES", "1048576");
  {
    const pid_t writer = endless_writer(fifo);
    expect_cli_error({"solve", fifo.string()}, {fifo.string(), "larger than the input limit of 1 MiB"});
    ::waitpid(writer, nullptr, 0);
  }
  {
    const pid_t writer = endless_writer(fifo);
    expect_cli_error({"kinematics", "--urdf", fifo.string(), "--q", "0"}, {fifo.string(), "larger than the input limit"});
    ::waitpid(writer, nullptr, 0);
  }
  // A scenario that names the FIFO as its URDF: the error names the key.
  write(dir / "case.yaml", "robot: {urdf: in.fifo}\nangle_unit: rad\nq: [0]\nmanipulator: {force: [1, 0, 0]}\n"
                           "human: {force: [0, 0, 0], limit: none}\nfaults: [[1]]\n");
  const pid_t writer = endless_writer(fifo);
  expect_cli_error({"solve", (dir / "case.yaml").string()}, {"case.yaml:1: robot.urdf: ", "larger than the input limit"});
  ::waitpid(writer, nullptr, 0);
}

TEST(BadDaysInput, ADevOfZerosIsReadUnderTheDefaultCap) {
  if (::geteuid() != 0) GTEST_SKIP() << "making device nodes needs root";
  const TempDir dir;
  std::string why;
  const fs::path zero = dir / "zero";
  if (!make_char_device(zero, 1, 5, why)) GTEST_SKIP() << why;
  ::unsetenv("FTFORCE_MAX_INPUT_BYTES");
  const auto start = std::chrono::steady_clock::now();
  expect_cli_error({"solve", zero.string()}, {zero.string(), "larger than the input limit of 16 MiB"});
  expect_cli_error({"kinematics", "--urdf", zero.string(), "--q", "0"}, {"larger than the input limit of 16 MiB"});
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(30));
}

// ---- 3, 4. forces the arm cannot make; condition numbers -----------------------------------

// A planar 2R arm, links of 1 m, standard DH; the task is [fx, fy] in the tool frame.
std::string two_link(const std::string& q, const std::string& extra = "", const std::string& force = "[10, 5]") {
  return "robot:\n"
         "  name: two-link\n"
         "  convention: standard\n"
         "  joints:\n"
         "    - {type: revolute, a: 1, alpha: 0, d: 0}\n"
         "    - {type: revolute, a: 1, alpha: 0, d: 0}\n"
         "angle_unit: deg\n"
         "q: " + q + "\n"
         "task: {frame: tool, components: [fx, fy]}\n"
         "manipulator: {force: " + force + "}\n"
         "human: {force: [1, 1], limit: none}\n"
         "faults: [[2]]\n"
         "strategies: [robot_first]\n" + extra;
}

ftforce::Chain two_link_chain() {
  ftforce::DhRow row;
  row.type = ftforce::JointType::Revolute;
  row.a = 1.0;
  return ftforce::dh::standard("two-link", {row, row});
}

// J_task (fx, fy rows of the tool-frame Jacobian) of the 2R arm at q (deg).
Eigen::MatrixXd two_link_jacobian(double q1_deg, double q2_deg) {
  Eigen::VectorXd q(2);
  q << q1_deg * std::numbers::pi / 180.0, q2_deg * std::numbers::pi / 180.0;
  const Eigen::MatrixXd j = ftforce::jacobian(two_link_chain(), q, ftforce::Frame::Tool);
  return j.topRows(2);
}

json solve_json(const fs::path& file, const std::vector<std::string>& more = {}) {
  std::vector<std::string> args = {"solve", file.string(), "--format", "json"};
  args.insert(args.end(), more.begin(), more.end());
  const CliRun run = run_cli(args);
  EXPECT_EQ(run.status, 0) << describe(args, run);
  return run.status == 0 ? json::parse(run.out) : json{};
}

bool any_warning(const json& report, const std::string& fragment) {
  for (const auto& w : report.at("warnings")) {
    if (w.get<std::string>().find(fragment) != std::string::npos) return true;
  }
  return false;
}

TEST(BadDaysUnreachable, TheResidualOfAForceTheArmCannotMakeIsReportedAndWarned) {
  const TempDir dir;
  write(dir / "straight.yaml", two_link("[30, 0]"));
  const json report = solve_json(dir / "straight.yaml");
  // Reference: the part of F outside the range of J_task (left singular vectors of the kept
  // singular values), by Eigen's SVD of the library's Jacobian.
  const Eigen::MatrixXd j = two_link_jacobian(30, 0);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(j, Eigen::ComputeFullU);
  const Eigen::Vector2d f(10, 5);
  Eigen::Vector2d made = Eigen::Vector2d::Zero();
  for (int i = 0; i < 2; ++i) {
    if (svd.singularValues()[i] > 1e-10 * svd.singularValues()[0]) made += svd.matrixU().col(i) * svd.matrixU().col(i).dot(f);
  }
  const Eigen::Vector2d residual = f - made;
  ASSERT_EQ(report.at("task_force_residual").size(), 2u);
  EXPECT_NEAR(report["task_force_residual"][0].get<double>(), residual[0], 1e-9);
  EXPECT_NEAR(report["task_force_residual"][1].get<double>(), residual[1], 1e-9);
  EXPECT_GT(residual.norm(), 1.0);  // the case really is unreachable: the tool x axis along the arm
  EXPECT_TRUE(any_warning(report, "cannot make this force")) << report["warnings"].dump();
  // The same in the table and the CSV.
  const CliRun table = run_cli({"solve", (dir / "straight.yaml").string()});
  EXPECT_NE(table.out.find("residual (not made)"), std::string::npos);
  EXPECT_NE(table.out.find("cannot make this force"), std::string::npos);
  EXPECT_NE(table.err.find("ftforce: warning: manipulator.force: the arm cannot make"), std::string::npos) << table.err;
  const CliRun csv = run_cli({"solve", (dir / "straight.yaml").string(), "--format", "csv"});
  EXPECT_NE(csv.out.find("# task_force_residual,"), std::string::npos) << csv.out;
  EXPECT_NE(csv.out.find("# warning,\"manipulator.force: the arm cannot make"), std::string::npos) << csv.out;

  // A pose where the arm can make it: zero residual, no warning.
  write(dir / "bent.yaml", two_link("[30, 90]"));
  const json bent = solve_json(dir / "bent.yaml");
  for (const auto& r : bent.at("task_force_residual")) EXPECT_NEAR(r.get<double>(), 0.0, 1e-12);
  EXPECT_FALSE(any_warning(bent, "cannot make"));
}

TEST(BadDaysUnreachable, StrictOrOnUnreachableErrorMakesItAnError) {
  const TempDir dir;
  write(dir / "straight.yaml", two_link("[30, 0]"));
  const fs::path out = dir / "out.json";
  expect_cli_error({"solve", (dir / "straight.yaml").string(), "--strict", "--output", out.string()},
                   {"straight.yaml:10: manipulator.force: the arm cannot make this force", "--strict"});
  EXPECT_FALSE(fs::exists(out));
  write(dir / "file.yaml", two_link("[30, 0]", "on_unreachable: error\n"));
  expect_cli_error({"solve", (dir / "file.yaml").string()},
                   {"file.yaml:10: manipulator.force: ", "on_unreachable: error"});
  // A reachable force passes --strict; on_unreachable takes only warn or error.
  write(dir / "bent.yaml", two_link("[30, 90]"));
  EXPECT_EQ(run_cli({"solve", (dir / "bent.yaml").string(), "--strict"}).status, 0);
  write(dir / "bad.yaml", two_link("[30, 90]", "on_unreachable: ignore\n"));
  expect_cli_error({"solve", (dir / "bad.yaml").string()}, {"bad.yaml:14: on_unreachable: unknown on_unreachable value 'ignore'"});
}

TEST(BadDaysCondition, NearASingularityTheConditionNumberIsReportedAndWarned) {
  const TempDir dir;
  write(dir / "near.yaml", two_link("[30, 1e-6]", "", "[10, 5]"));
  const json report = solve_json(dir / "near.yaml");
  const Eigen::MatrixXd j = two_link_jacobian(30, 1e-6);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(j);
  const double expected = svd.singularValues()[0] / svd.singularValues()[1];
  EXPECT_GT(expected, 1e6);
  ASSERT_TRUE(report.at("condition_number").is_number()) << report.dump();
  EXPECT_NEAR(report["condition_number"].get<double>() / expected, 1.0, 1e-6);
  EXPECT_EQ(report.at("rank"), 2);
  EXPECT_TRUE(any_warning(report, "near a singularity")) << report["warnings"].dump();
  // A well-conditioned pose: no such warning, and the number agrees with the SVD too.
  write(dir / "bent.yaml", two_link("[30, 90]"));
  const json bent = solve_json(dir / "bent.yaml");
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd_bent(two_link_jacobian(30, 90));
  EXPECT_NEAR(bent["condition_number"].get<double>(), svd_bent.singularValues()[0] / svd_bent.singularValues()[1],
              1e-12);
  EXPECT_FALSE(any_warning(bent, "singularity"));
}

TEST(BadDaysCondition, PerFaultConditionNumberOfPkAgreesWithTheSvd) {
  const TempDir dir;
  write(dir / "planar.yaml",
        "robot: planar3\nangle_unit: deg\nq: [20, 40, -30]\ntask: {components: [fx, fy]}\n"
        "manipulator: {force: [3, 4]}\nhuman: {force: [0, 0], limit: none}\nfaults: [[1], [3], [1, 2, 3]]\n"
        "strategies: [robot_first]\n");
  const json report = solve_json(dir / "planar.yaml");
  // Reference: P = pinv(J_task^T) by SVD, its healthy columns, their singular values.
  const ftforce::Chain chain = ftforce::robots::planar3();
  Eigen::VectorXd q(3);
  q << 20, 40, -30;
  q *= std::numbers::pi / 180.0;
  const Eigen::MatrixXd j = ftforce::jacobian(chain, q, ftforce::Frame::Tool).topRows(2);
  const Eigen::MatrixXd p = Eigen::MatrixXd(j.transpose()).completeOrthogonalDecomposition().pseudoInverse();
  const std::vector<std::vector<int>> healthy = {{1, 2}, {0, 1}};
  for (std::size_t k = 0; k < healthy.size(); ++k) {
    Eigen::MatrixXd pk(2, 2);
    for (int c = 0; c < 2; ++c) pk.col(c) = p.col(healthy[k][static_cast<std::size_t>(c)]);
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(pk);
    const double expected = svd.singularValues()[0] / svd.singularValues()[1];
    EXPECT_NEAR(report["faults"][k]["condition_number"].get<double>(), expected, 1e-9 * expected) << k;
  }
  EXPECT_TRUE(report["faults"][2]["condition_number"].is_null());  // every joint locked: no Pk
}

TEST(BadDaysCondition, SolverConditionNumbersAreNoexceptAndDoNotAllocate) {
  ftforce::ForceTask task;
  task.components = ftforce::ForceTask::forces();
  task.joints = {0, 1, 2};
  ftforce::Solver solver(ftforce::robots::puma560(), task);
  static_assert(noexcept(solver.condition_number()));
  static_assert(noexcept(solver.reduced_condition_number()));
  EXPECT_TRUE(std::isnan(solver.condition_number()));  // no state yet
  ftforce::Cooperation state;
  state.q = Eigen::VectorXd::Constant(6, 0.4);
  state.manipulator_force = Eigen::Vector3d(10, 20, 5);
  state.human_force = Eigen::Vector3d(1, 1, 1);
  state.human_min = Eigen::Vector3d::Constant(-50);
  state.human_max = Eigen::Vector3d::Constant(50);
  ASSERT_EQ(solver.set_state(state), ftforce::Status::Ok);
  ftforce::Result result;
  ASSERT_GE(solver.solve(ftforce::FaultSet{1}, ftforce::Strategy::RobotFirst, result), ftforce::Status::Ok);
  ftforce::heap::calls = 0;
  ftforce::heap::counting = true;
  const double c = solver.condition_number();
  const double ck = solver.reduced_condition_number();
  ftforce::heap::counting = false;
  EXPECT_EQ(ftforce::heap::calls.load(), 0);
  const Eigen::MatrixXd j = solver.jacobian()(Eigen::seqN(0, 3), Eigen::seqN(0, 3));
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(j);
  EXPECT_NEAR(c, svd.singularValues()[0] / svd.singularValues()[2], 1e-9 * c);
  Eigen::MatrixXd pk(3, 2);
  pk << solver.task_pinv().col(0), solver.task_pinv().col(2);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd_k(pk);
  EXPECT_NEAR(ck, svd_k.singularValues()[0] / svd_k.singularValues()[1], 1e-9 * ck);
}

// ---- 6. long echoed values are cut --------------------------------------------------------

TEST(BadDaysEcho, AFiveMegabyteRobotNameIsCutAndQuick) {
  const TempDir dir;
  const std::string name(5 << 20, 'r');
  write(dir / "long.yaml", "robot: " + name + "\nangle_unit: deg\nq: [0]\nmanipulator: {force: [1, 0, 0]}\n"
                            "human: {force: [0, 0, 0], limit: none}\nfaults: [[1]]\n");
  const auto start = std::chrono::steady_clock::now();
  const CliRun run = run_cli({"solve", (dir / "long.yaml").string()});
  const CliRun cli = run_cli({"kinematics", "--robot", name.substr(0, 100000), "--q", "0"});
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(20));  // was 10.6 s for the first alone
  EXPECT_EQ(run.status, 2);
  EXPECT_LT(run.err.size(), 600u) << run.err.substr(0, 600);
  EXPECT_NE(run.err.find("unknown robot '" + std::string(80, 'r') + "...' (" + std::to_string(name.size()) + " bytes)"),
            std::string::npos)
      << run.err.substr(0, 600);
  EXPECT_EQ(cli.status, 2);
  EXPECT_LT(cli.err.size(), 600u) << cli.err.substr(0, 600);
}

// ---- 7. overflow names the key and the line ------------------------------------------------

TEST(BadDaysOverflow, TheErrorNamesTheKeyAndTheLineThatOverflows) {
  const TempDir dir;
  write(dir / "force.yaml", two_link("[30, 90]", "", "[1e154, 1e154]"));
  expect_cli_error({"solve", (dir / "force.yaml").string()},
                   {"force.yaml:10: manipulator.force[0]: 1e154 is so large", "overflow"});
  write(dir / "length.yaml",
        "robot:\n  convention: standard\n  joints:\n    - {type: revolute, a: 1e200, alpha: 0, d: 0}\n"
        "    - {type: revolute, a: 1, alpha: 0, d: 0}\nangle_unit: deg\nq: [30, 90]\n"
        "task: {components: [fx, fy]}\nmanipulator: {force: [10, 5]}\nhuman: {force: [0, 0], limit: none}\n"
        "faults: [[2]]\n");
  expect_cli_error({"solve", (dir / "length.yaml").string()}, {"length.yaml:4: robot.joints[0].a: 1e200 is so large"});
}

// ---- 8. the table prints the bounded motor torque ------------------------------------------

TEST(BadDaysTable, TheBoundedQuantityGPlusTauPlusUIsPrinted) {
  const std::string file = FTFORCE_SOURCE_DIR "/examples/scenarios/ur5e_wrist_limits.yaml";
  const json report = solve_json(file);
  ASSERT_EQ(report.at("torque_bound"), "motor");
  const CliRun table = run_cli({"solve", file});
  ASSERT_EQ(table.status, 0) << table.err;
  // The pre-fault row and, per strategy, G + tau + U, to the table's 4 decimals.
  std::istringstream lines(table.out);
  std::vector<std::vector<double>> rows;
  std::vector<double> prefault;
  for (std::string line; std::getline(lines, line);) {
    const bool strategy_row = line.rfind("    motor G + tau + U", 0) == 0;
    const bool prefault_row = line.rfind("  motor torque G + tau", 0) == 0;
    if (!strategy_row && !prefault_row) continue;
    std::istringstream cells(line.substr(26));
    std::vector<double> values;
    for (std::string cell; cells >> cell;) values.push_back(cell == "locked" ? NAN : std::stod(cell));
    (prefault_row ? prefault : rows.emplace_back()) = values;
  }
  const auto& g = report["gravity_torque"];
  ASSERT_EQ(prefault.size(), g.size());
  for (std::size_t i = 0; i < g.size(); ++i) {
    EXPECT_NEAR(prefault[i], g[i].get<double>() + report["torque"][i].get<double>(), 6e-5);
  }
  std::size_t row = 0;
  for (const auto& fault : report["faults"]) {
    for (const auto& [name, strategy] : fault["strategies"].items()) {
      ASSERT_LT(row, rows.size()) << "no motor torque row for " << name;
      for (std::size_t i = 0; i < g.size(); ++i) {
        const auto& tau = strategy["torque"][i];
        if (tau.is_null()) {
          EXPECT_TRUE(std::isnan(rows[row][i]));
        } else {
          EXPECT_NEAR(rows[row][i], g[i].get<double>() + tau.get<double>(), 6e-5) << name << " joint " << i;
        }
      }
      ++row;
    }
  }
  EXPECT_EQ(row, rows.size());
}

// ---- 9. --version; robots lists the joints -------------------------------------------------

TEST(BadDaysCli, VersionIsTheCmakeProjectVersion) {
  const std::string cmake = read_file(FTFORCE_SOURCE_DIR "/CMakeLists.txt");
  std::smatch match;
  ASSERT_TRUE(std::regex_search(cmake, match, std::regex(R"(project\(ftforce VERSION ([0-9.]+))")));
  const CliRun run = run_cli({"--version"});
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(run.out, "ftforce " + match[1].str() + "\n");
}

TEST(BadDaysCli, RobotsListsJointNamesAndLimits) {
  const CliRun run = run_cli({"robots", "--format", "json"});
  ASSERT_EQ(run.status, 0) << run.err;
  const json list = json::parse(run.out).at("robots");
  const CliRun table = run_cli({"robots"});
  ASSERT_EQ(list.size(), ftforce::robots::names().size());
  for (const auto& entry : list) {
    const ftforce::Chain chain = ftforce::robots::by_name(entry.at("name"));
    ASSERT_EQ(entry.at("joints").size(), static_cast<std::size_t>(chain.dof()));
    for (int i = 0; i < chain.dof(); ++i) {
      const json& joint = entry["joints"][static_cast<std::size_t>(i)];
      const ftforce::Joint& expected = chain.joint(i);
      EXPECT_EQ(joint.at("number"), i + 1);
      EXPECT_EQ(joint.at("name"), expected.name);
      const auto same = [](const json& value, double limit) {
        return std::isfinite(limit) ? value.is_number() && value.get<double>() == limit : value.is_null();
      };
      EXPECT_TRUE(same(joint.at("q_min"), expected.q_min)) << joint.dump();
      EXPECT_TRUE(same(joint.at("q_max"), expected.q_max)) << joint.dump();
      EXPECT_TRUE(same(joint.at("torque_min"), expected.torque_min)) << joint.dump();
      EXPECT_TRUE(same(joint.at("torque_max"), expected.torque_max)) << joint.dump();
      EXPECT_NE(table.out.find(" " + expected.name + " "), std::string::npos) << expected.name;
    }
  }
}

// ---- 10. CSV carries the state before the fault and the warnings ---------------------------

TEST(BadDaysCsv, CommentLinesCarryThePrefaultStateAndWarnings) {
  const std::string file = FTFORCE_SOURCE_DIR "/examples/scenarios/paper_case2.yaml";
  const json report = solve_json(file);
  const CliRun csv = run_cli({"solve", file, "--format", "csv"});
  ASSERT_EQ(csv.status, 0) << csv.err;
  std::map<std::string, std::vector<std::string>> comments;
  std::istringstream lines(csv.out);
  std::string header;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("# ", 0) != 0) {
      header = line;
      break;
    }
    std::vector<std::string> fields(1);  // split at every comma, keeping empty fields
    for (const char c : line.substr(2)) {
      if (c == ',') {
        fields.emplace_back();
      } else {
        fields.back() += c;
      }
    }
    const std::string key = fields.front();
    comments[key] = std::vector<std::string>(fields.begin() + 1, fields.end());
  }
  EXPECT_EQ(header.rfind("fault,strategy,status,rank,", 0), 0u) << header;
  for (const char* key : {"task_force", "manipulator_force", "human_force", "torque", "gravity_torque"}) {
    ASSERT_EQ(comments[key].size(), report.at(key).size()) << key;
    for (std::size_t i = 0; i < comments[key].size(); ++i) {
      EXPECT_EQ(std::stod(comments[key][i]), report[key][i].get<double>()) << key << " " << i;  // full precision
    }
  }
  EXPECT_EQ(comments["joint_names"], (std::vector<std::string>{"joint1", "joint2", "joint3"}));
  EXPECT_EQ(comments["rank"], (std::vector<std::string>{std::to_string(report.at("rank").get<int>())}));
  EXPECT_EQ(comments["torque_limit_max"], (std::vector<std::string>{"", "", ""}));  // none: empty fields
  ASSERT_FALSE(comments["torque_bound"].empty());
  EXPECT_EQ(comments["torque_bound"][0], report.at("torque_bound").get<std::string>());
  EXPECT_EQ(std::stod(comments["condition_number"].at(0)), report.at("condition_number").get<double>());
}

// ---- 11. no -0, plurals --------------------------------------------------------------------

TEST(BadDaysText, NegativeZeroIsPrintedAsZero) {
  const TempDir dir;
  // A human limit [0, 0] is negated into -0 for its minimum.
  write(dir / "zero.yaml", two_link("[30, 90]", "", "[10, 5]"));
  std::string text = read_file(dir / "zero.yaml");
  const std::string human = "human: {force: [1, 1], limit: none}";
  text.replace(text.find(human), human.size(), "human: {force: [0, 0], limit: [0, 0]}");
  write(dir / "zero.yaml", text);
  const CliRun json_run = run_cli({"solve", (dir / "zero.yaml").string(), "--format", "json"});
  ASSERT_EQ(json_run.status, 0) << json_run.err;
  EXPECT_EQ(json_run.out.find("-0.0"), std::string::npos);
  EXPECT_TRUE(json::parse(json_run.out)["human_limit"]["min"][0] == 0.0);
  const CliRun csv = run_cli({"solve", (dir / "zero.yaml").string(), "--format", "csv"});
  EXPECT_EQ(csv.out.find(",-0,"), std::string::npos) << csv.out;
  EXPECT_EQ(csv.out.find(",-0\n"), std::string::npos) << csv.out;
  // In a message: the human outside a [0, 0] limit (no answer before the fault: exit 3, the
  // document complete, the failure named on stderr).
  text.replace(text.find("human: {force: [0, 0]"), 21, "human: {force: [3, 0]");
  write(dir / "zero.yaml", text);
  const CliRun failed = run_cli({"solve", (dir / "zero.yaml").string()});
  EXPECT_EQ(failed.status, 3) << failed.err;
  EXPECT_NE(failed.err.find("outside its limit [0, 0]"), std::string::npos) << failed.err;
  EXPECT_EQ(failed.err.find("-0"), std::string::npos) << failed.err;
}

TEST(BadDaysText, OneJointIsSingular) {
  const TempDir dir;
  write(dir / "one.urdf",
        "<robot name=\"one\"><link name=\"a\"/><link name=\"b\"/>"
        "<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/><axis xyz=\"0 0 1\"/>"
        "<limit effort=\"1\" velocity=\"1\" lower=\"-1\" upper=\"1\"/></joint></robot>");
  const CliRun run = run_cli({"kinematics", "--urdf", (dir / "one.urdf").string(), "--q", "0.1,0.2"});
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("has 1 joint"), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find("1 joints"), std::string::npos) << run.err;
  const CliRun table = run_cli({"kinematics", "--urdf", (dir / "one.urdf").string(), "--q", "0.1"});
  EXPECT_NE(table.out.find("(1 joint)"), std::string::npos) << table.out;
  Eigen::VectorXd q(2);
  q << 0.1, 0.2;
  try {
    (void)ftforce::tool_pose(ftforce::urdf::load_file((dir / "one.urdf").string()).chain, q);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("has 1 joint"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find("1 joints"), std::string::npos) << e.what();
  }
}

// ---- 12. one number reader -----------------------------------------------------------------

TEST(BadDaysNumbers, FilesAndTheCommandLineAcceptAndRefuseTheSameNumbers) {
  const TempDir dir;
  struct Case {
    std::string text;
    bool accepted;
  };
  const std::vector<Case> cases = {{"1e-400", false}, {"-1e-400", false}, {"1e999", false}, {"5e-324", true},
                                   {"+5", true},      {"-.5", true},      {"1.", true},     {"0x10", false},
                                   {"inf", false},    {"nan", false},     {".inf", false},  {"1_0", false},
                                   {"+-5", false},    {"2.5e+2", true}};
  for (const Case& c : cases) {
    write(dir / "q.yaml", "robot: planar3\nangle_unit: rad\nq: [0.1, " + c.text +
                              ", 0.3]\nmanipulator: {force: [1, 2, 0]}\nhuman: {force: [0, 0, 0], limit: none}\n"
                              "faults: [[1]]\nstrategies: [robot_first]\n");
    const CliRun file = run_cli({"solve", (dir / "q.yaml").string()});
    const CliRun cli = run_cli({"kinematics", "--robot", "planar3", "--q", "0.1," + c.text + ",0.3"});
    EXPECT_EQ(file.status, c.accepted ? 0 : 2) << c.text << ": " << file.err;
    EXPECT_EQ(cli.status, c.accepted ? 0 : 2) << c.text << ": " << cli.err;
  }
  // The same words for the same problem.
  const ftforce::NumberText tiny = ftforce::read_number("1e-400");
  EXPECT_FALSE(tiny.ok);
  write(dir / "q.yaml", "robot: planar3\nangle_unit: rad\nq: [0.1, 1e-400, 0.3]\nmanipulator: {force: [1, 2, 0]}\n"
                        "human: {force: [0, 0, 0], limit: none}\nfaults: [[1]]\n");
  expect_cli_error({"solve", (dir / "q.yaml").string()}, {"q.yaml:3: q[1]: '1e-400' " + tiny.problem});
  expect_cli_error({"kinematics", "--robot", "planar3", "--q", "0.1,1e-400,0.3"}, {"'1e-400' " + tiny.problem});
  EXPECT_EQ(ftforce::read_number("5e-324").value, 5e-324);
  EXPECT_EQ(ftforce::read_number("+2.5e+2").value, 250.0);
}

// ---- 13. DOCTYPE and entities in URDF ------------------------------------------------------

TEST(BadDaysUrdf, DoctypeOrEntitiesAreSaidToBeUnsupported) {
  const std::string body =
      "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/><joint name=\"j\" type=\"revolute\">"
      "<parent link=\"a\"/><child link=\"b\"/><axis xyz=\"0 0 1\"/><limit effort=\"1\" velocity=\"1\" "
      "lower=\"-1\" upper=\"1\"/></joint></robot>";
  const std::vector<std::pair<std::string, std::string>> heads = {
      {"<?xml version=\"1.0\"?>\n<!DOCTYPE robot>\n", "(line 2)"},
      {"<!DOCTYPE robot [\n<!ENTITY len \"0.5\">\n]>\n", "(line 1)"}};
  for (const auto& [head, line] : heads) {
    try {
      (void)ftforce::urdf::load_string(head + body, {}, "d.urdf");
      ADD_FAILURE() << "accepted: " << head;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("DOCTYPE and entity declarations are not supported"), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find(line), std::string::npos) << e.what();
    }
  }
}

// ---- docs: the JSON example is the program's ------------------------------------------------

TEST(BadDaysDocs, TheJsonExampleOfTheScenarioFormatMatchesTheProgram) {
  const std::string doc = read_file(FTFORCE_SOURCE_DIR "/docs/scenario-format.md");
  const json report = solve_json(FTFORCE_SOURCE_DIR "/examples/scenarios/paper_case2.yaml");
  const json& optimal = report["faults"][0]["strategies"]["optimal"];
  std::smatch match;
  ASSERT_TRUE(std::regex_search(doc, match, std::regex(R"("iterations": ([0-9]+))")));
  EXPECT_EQ(std::stoi(match[1].str()), optimal.at("iterations").get<int>());
  ASSERT_TRUE(std::regex_search(doc, match, std::regex(R"("final_jump_norm": ([0-9.]+))")));
  EXPECT_NEAR(std::stod(match[1].str()), report["faults"][0]["strategies"]["robot_first"]["final_jump_norm"].get<double>(),
              1e-4);
  ASSERT_TRUE(std::regex_search(doc, match, std::regex(R"("rank": ([0-9]+), "condition_number": ([0-9.]+))")));
  EXPECT_EQ(std::stoi(match[1].str()), report.at("rank").get<int>());
  EXPECT_NEAR(std::stod(match[2].str()), report.at("condition_number").get<double>(), 1e-4);
  ASSERT_TRUE(std::regex_search(doc, match, std::regex(R"("rank": ([0-9]+), "condition_number": ([0-9.]+), "jump)")));
  EXPECT_EQ(std::stoi(match[1].str()), report["faults"][0].at("rank").get<int>());
  EXPECT_NEAR(std::stod(match[2].str()), report["faults"][0].at("condition_number").get<double>(), 1e-4);
}

}  // namespace
