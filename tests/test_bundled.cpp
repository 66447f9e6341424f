// test_bundled.cpp — a project that stands on its own: the robot files it bundles (robots/,
// bundled.hpp), how a URDF name resolves to them, and a check that no tracked file points
// outside the repository or at one machine's folders.
// Touches only fresh folders under the system's temporary directory.
#include "support/cli.hpp"
#include "support/env.hpp"

#include "ftforce/bundled.hpp"
#include "ftforce/kinematics.hpp"
#include "ftforce/robots.hpp"
#include "ftforce/scenario.hpp"
#include "ftforce/urdf.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ftforce::test::read_file;
using ftforce::test::run_cli;
using ftforce::test::scratch_dir;

const fs::path kSource = FTFORCE_SOURCE_DIR;
const fs::path kRobots = kSource / "robots";

using ftforce::test::ScopedEnv;

// The files of the repository a check must read: git's tracked files where the source is a
// git checkout (as CI's clone is), else every file outside build folders.
std::vector<fs::path> repository_files() {
  std::vector<fs::path> files;
  const std::string command = "git -C '" + kSource.string() + "' ls-files -z 2>/dev/null";
  if (FILE* pipe = ::popen(command.c_str(), "r")) {
    std::string name;
    for (int c = std::fgetc(pipe); c != EOF; c = std::fgetc(pipe)) {
      if (c == '\0') {
        files.push_back(name);
        name.clear();
      } else {
        name += static_cast<char>(c);
      }
    }
    ::pclose(pipe);
  }
  if (!files.empty()) return files;
  for (auto it = fs::recursive_directory_iterator(kSource); it != fs::recursive_directory_iterator(); ++it) {
    const std::string top = fs::relative(it->path(), kSource).begin()->string();
    if (it->is_directory() && (top == ".git" || top.rfind("build", 0) == 0)) {
      it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file()) files.push_back(fs::relative(it->path(), kSource));
  }
  return files;
}

// The patterns are assembled so that this file does not contain them itself.
TEST(Repository, NoTrackedFilePointsOutsideTheRepositoryOrAtAMachine) {
  const std::vector<fs::path> files = repository_files();
  ASSERT_GT(files.size(), 50u) << "the repository's files were not found under " << kSource;
  const std::string up = std::string("..") + "/shared";
  const std::vector<std::string> everywhere = {up, std::string("/") + "work/", std::string("/") + "home/",
                                               std::string("/") + "root/"};
  const std::string tmp = std::string("/") + "tmp/";
  int read = 0;
  for (const fs::path& file : files) {
    const std::string text = read_file(kSource / file);
    if (text.find('\0') != std::string::npos) continue;  // binary (pictures)
    ++read;
    std::vector<std::string> patterns = everywhere;
    const bool test_file = file.begin()->string() == "tests";
    if (!test_file) patterns.push_back(tmp);
    for (const std::string& pattern : patterns) {
      const std::size_t at = text.find(pattern);
      if (at == std::string::npos) continue;
      const std::size_t line = 1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
      ADD_FAILURE() << file.string() << ":" << line << ": names '" << pattern
                    << "' (a clone alone must build, run and pass its tests; no machine paths)";
    }
  }
  EXPECT_GT(read, 50);
}

// The folder, the table in bundled.cpp and robots/README.md list the same files, and every
// licence file the README names is there.
TEST(Bundled, FolderTableAndReadmeAgree) {
  std::set<std::string> in_folder;
  for (const fs::directory_entry& entry : fs::directory_iterator(kRobots)) {
    if (entry.path().extension() == ".urdf") in_folder.insert(entry.path().filename().string());
  }
  std::set<std::string> in_table;
  for (const ftforce::bundled::UrdfFile& file : ftforce::bundled::urdf_files()) in_table.insert(file.file);
  EXPECT_EQ(in_folder, in_table);
  EXPECT_GE(in_table.size(), 12u);

  const std::string readme = read_file(kRobots / "README.md");
  for (const std::string& file : in_table) {
    EXPECT_NE(readme.find("`" + file + "`"), std::string::npos) << file << " is not in robots/README.md";
  }
  std::size_t at = 0;
  int licences = 0;
  while ((at = readme.find("LICENSES/", at)) != std::string::npos) {
    const std::size_t end = readme.find_first_of(")]` \n", at);
    const std::string name = readme.substr(at, end - at);
    at = end;
    if (name == "LICENSES/") continue;  // the folder itself
    EXPECT_TRUE(fs::is_regular_file(kRobots / name)) << name << " is named in robots/README.md but missing";
    ++licences;
  }
  EXPECT_GE(licences, 4);
}

// Every bundled file loads with its table's base and tip, to a chain with limits on every joint
// but the one model without <limit> tags.
TEST(Bundled, EveryFileLoadsWithItsArm) {
  for (const ftforce::bundled::UrdfFile& file : ftforce::bundled::urdf_files()) {
    SCOPED_TRACE(file.file);
    const ftforce::urdf::LoadReport report =
        ftforce::urdf::load_file((kRobots / file.file).string(), {file.base_link, file.tip_link});
    EXPECT_EQ(report.base_link, file.base_link);
    EXPECT_EQ(report.tip_link, file.tip_link);
    EXPECT_GE(report.chain.dof(), 6);
    EXPECT_LE(report.chain.dof(), 7);
  }
}

// The test binary lives in build/tests/: its bundled folder is build/share/ftforce/robots,
// which the build links to the source tree's robots/.
TEST(Bundled, TheBuildFindsTheSourceTreeFolder) {
  ASSERT_FALSE(ftforce::bundled::robots_dir().empty());
  EXPECT_EQ(fs::canonical(ftforce::bundled::robots_dir()), fs::canonical(kRobots));
}

TEST(Bundled, EnvironmentFolderComesFirst) {
  const fs::path dir = scratch_dir("robots_env");
  fs::copy_file(kRobots / "drake_panda_arm.urdf", dir / "drake_panda_arm.urdf");
  ScopedEnv env("FTFORCE_ROBOTS_DIR", dir.string());
  EXPECT_EQ(ftforce::bundled::search_dirs().front(), dir.string());
  const ftforce::bundled::LocatedUrdf found = ftforce::bundled::locate_urdf("drake_panda_arm.urdf");
  EXPECT_EQ(found.path, (dir / "drake_panda_arm.urdf").string());
  EXPECT_TRUE(found.in_bundled_folder);
  ASSERT_NE(found.entry, nullptr);
  EXPECT_EQ(found.entry->tip_link, "panda_link8");
  // A file only in the source tree's folder is still found after the environment's folder.
  EXPECT_EQ(fs::canonical(ftforce::bundled::locate_urdf("ur-noetic_ur5e.urdf").path),
            fs::canonical(kRobots / "ur-noetic_ur5e.urdf"));
  fs::remove_all(dir);
}

// A path that exists wins over a bundled file of the same name; a missing one lists where
// it was looked for.
TEST(Bundled, APathComesBeforeABundledName) {
  const fs::path dir = scratch_dir("robots_path_first");
  std::ofstream(dir / "ur-noetic_ur5e.urdf") << R"(<robot name="two"><link name="a"/><link name="b"/>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
  <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>)";
  const ftforce::bundled::LocatedUrdf found = ftforce::bundled::locate_urdf("ur-noetic_ur5e.urdf", dir.string());
  EXPECT_EQ(found.path, (dir / "ur-noetic_ur5e.urdf").string());
  EXPECT_FALSE(found.in_bundled_folder);
  EXPECT_EQ(found.entry, nullptr);
  EXPECT_EQ(ftforce::urdf::load_named("ur-noetic_ur5e.urdf", {}, dir.string()).chain.dof(), 1);
  fs::remove_all(dir);
}

TEST(Bundled, ANameFoundNowhereListsWhereItLooked) {
  const fs::path dir = scratch_dir("robots_nowhere");
  try {
    (void)ftforce::bundled::locate_urdf("no_such_robot.urdf", dir.string());
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("URDF 'no_such_robot.urdf' not found"), std::string::npos) << what;
    EXPECT_NE(what.find((dir / "no_such_robot.urdf").string()), std::string::npos) << what;
    EXPECT_NE(what.find(ftforce::bundled::robots_dir() + "/no_such_robot.urdf"), std::string::npos) << what;
  }
  // A name with a folder part is a path only: the bundled folder is not searched for it.
  try {
    (void)ftforce::bundled::locate_urdf("sub/ur-noetic_ur5e.urdf", dir.string());
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).find(ftforce::bundled::robots_dir()), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

// A scenario that names erd_panda.urdf gets the arm panda_link0 -> panda_link8; the same file
// by path, without base and tip, has an ambiguous default tip (the fingers branch).
TEST(Bundled, AScenarioNamesABundledFileAndGetsItsArm) {
  const fs::path dir = scratch_dir("robots_scenario");
  const std::string body = "angle_unit: deg\nq: [0, -30, 0, -120, 0, 90, 45]\n"
                           "task: {frame: tool, components: [fx, fy, fz]}\n"
                           "manipulator: {force: [5, 0, 10]}\nhuman: {force: [0, 0, 5], limit: [20, 20, 20]}\n"
                           "faults: [[4]]\n";
  std::ofstream(dir / "named.yaml") << "robot: {urdf: erd_panda.urdf}\n" << body;
  const ftforce::Scenario named = ftforce::load_scenario_file((dir / "named.yaml").string());
  EXPECT_TRUE(named.robot.urdf_bundled);
  EXPECT_EQ(named.robot.base_link, "panda_link0");
  EXPECT_EQ(named.robot.tip_link, "panda_link8");
  EXPECT_EQ(named.chain.dof(), 7);
  // The URDF chain is Franka's modified DH table (the built-in panda) to 1e-9 m.
  const Eigen::VectorXd q = named.state.q;
  EXPECT_LT((ftforce::tool_pose(named.chain, q).matrix() - ftforce::tool_pose(ftforce::robots::panda(), q).matrix())
                .cwiseAbs()
                .maxCoeff(),
            1e-9);

  std::ofstream(dir / "by_path.yaml") << "robot: {urdf: " << (kRobots / "erd_panda.urdf").string() << "}\n" << body;
  try {
    (void)ftforce::load_scenario_file((dir / "by_path.yaml").string());
    FAIL() << "no error";
  } catch (const ftforce::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("ambiguous"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

// The CLI: a bundled name on --urdf, checked against the built-in ur5e (UR's DH table).
TEST(BundledCli, KinematicsByBundledNameIsTheUr5eTable) {
  const auto run = run_cli({"kinematics", "--urdf", "ur-noetic_ur5e.urdf", "--q", "0.3,-1.2,1.5,-0.4,1.1,0.2",
                            "--frame", "base", "--format", "json"});
  ASSERT_EQ(run.status, 0) << run.err;
  const json j = json::parse(run.out);
  Eigen::VectorXd q(6);
  q << 0.3, -1.2, 1.5, -0.4, 1.1, 0.2;
  const ftforce::Jacobian reference = ftforce::jacobian(ftforce::robots::ur5e(), q, ftforce::Frame::Base);
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) EXPECT_NEAR(j["jacobian"][r][c].get<double>(), reference(r, c), 1e-8) << r << "," << c;
  }
}

TEST(BundledCli, RobotsListsTheBundledFilesWithTheirJoints) {
  const auto run = run_cli({"robots", "--format", "json"});
  ASSERT_EQ(run.status, 0) << run.err;
  const json j = json::parse(run.out);
  EXPECT_EQ(fs::canonical(j["urdf_folder"].get<std::string>()), fs::canonical(kRobots));
  ASSERT_EQ(j["urdf_files"].size(), ftforce::bundled::urdf_files().size());
  for (const json& file : j["urdf_files"]) {
    SCOPED_TRACE(file.dump());
    EXPECT_FALSE(file.contains("problem"));
    const ftforce::urdf::LoadReport report = ftforce::urdf::load_file(
        (kRobots / file["file"].get<std::string>()).string(), {file["base"].get<std::string>(), file["tip"].get<std::string>()});
    EXPECT_EQ(file["dof"].get<int>(), report.chain.dof());
  }
  const auto table = run_cli({"robots"});
  ASSERT_EQ(table.status, 0) << table.err;
  EXPECT_NE(table.out.find("erd_panda.urdf"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("panda_link0 -> panda_link8"), std::string::npos) << table.out;
}

// Joint names are printed whole, and the columns numbered (the Panda's names are 12 characters).
TEST(BundledCli, KinematicsTablePrintsJointNamesWhole) {
  const auto run = run_cli({"kinematics", "--urdf", "drake_panda_arm.urdf", "--q", "0,0,0,-1,0,1,0"});
  ASSERT_EQ(run.status, 0) << run.err;
  for (int i = 1; i <= 7; ++i) {
    EXPECT_NE(run.out.find(std::to_string(i) + " panda_joint" + std::to_string(i)), std::string::npos) << run.out;
  }
  EXPECT_EQ(run.out.find("panda_joint panda_joint"), std::string::npos) << run.out;
}

TEST(BundledCli, ANameFoundNowhereIsOneLineListingWhereItLooked) {
  ftforce::test::expect_cli_error({"kinematics", "--urdf", "no_such_robot.urdf", "--q", "0"},
                                  {"URDF 'no_such_robot.urdf' not found: looked at", "/no_such_robot.urdf'"});
}

}  // namespace
