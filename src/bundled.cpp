// src/bundled.cpp — see bundled.hpp. The table below mirrors robots/README.md; a test
// checks that the folder and the table list the same files. FTFORCE_FALLBACK_ROBOTS_DIR
// comes from the build (CMakeLists.txt), "" when none.
#include "ftforce/bundled.hpp"

#include <dlfcn.h>

#ifndef FTFORCE_FALLBACK_ROBOTS_DIR
#define FTFORCE_FALLBACK_ROBOTS_DIR ""
#endif

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace ftforce::bundled {

namespace fs = std::filesystem;

const std::vector<UrdfFile>& urdf_files() {
  static const std::vector<UrdfFile> files = {
      {"ur-noetic_ur5e.urdf", "UR5e", "base", "tool0"},
      {"ur-noetic_ur5.urdf", "UR5 (CB3)", "base", "tool0"},
      {"erd_ur5_robot.urdf", "UR5", "base", "tool0"},
      {"erd_ur5_joint_limited_robot.urdf", "UR5, joint-limited", "base", "tool0"},
      {"erd_panda.urdf", "Franka Emika Panda with hand", "panda_link0", "panda_link8"},
      {"drake_panda_arm.urdf", "Franka Emika Panda arm", "panda_link0", "panda_link8"},
      {"drake_iiwa14_no_collision.urdf", "KUKA LBR iiwa 14 R820", "base", "iiwa_link_ee_kuka"},
      {"drake_benchmark_kuka_iiwa_robot.urdf", "KUKA LBR iiwa 14 (no limits)", "base", "iiwa_link_7"},
      {"bullet_kuka_iiwa_model.urdf", "KUKA LBR iiwa 14", "lbr_iiwa_link_0", "lbr_iiwa_link_7"},
      {"tesseract_lbr_iiwa_14_r820.urdf", "KUKA LBR iiwa 14 R820 (ROS-Industrial)", "base_link", "tool0"},
      {"tesseract_iiwa7.urdf", "KUKA LBR iiwa 7 R800", "link_0", "ikfast_tcp_link"},
      {"rtb_puma560_robot.urdf", "PUMA 560 (visual model, not Corke's DH)", "link1", "link7"},
  };
  return files;
}

const UrdfFile* find_urdf_file(const std::string& file_name) {
  for (const UrdfFile& entry : urdf_files()) {
    if (entry.file == file_name) return &entry;
  }
  return nullptr;
}

namespace {

// The file of the binary this code is linked into: the executable, or a shared object such
// as a Python extension. /proc/self/exe is the reliable name of the executable; dladdr names
// a shared object as it was loaded.
std::vector<fs::path> own_binaries() {
  std::vector<fs::path> binaries;
  std::error_code ec;
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&search_dirs), &info) != 0 && info.dli_fname != nullptr &&
      info.dli_fname[0] == '/') {
    const fs::path object = fs::canonical(info.dli_fname, ec);
    if (!ec) binaries.push_back(object);
  }
  const fs::path exe = fs::canonical("/proc/self/exe", ec);
  if (!ec && (binaries.empty() || binaries.front() != exe)) binaries.push_back(exe);
  return binaries;
}

}  // namespace

std::vector<std::string> search_dirs() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("FTFORCE_ROBOTS_DIR"); env != nullptr && env[0] != '\0') dirs.emplace_back(env);
  for (const fs::path& binary : own_binaries()) {
    fs::path folder = binary.parent_path();
    for (int level = 0; level <= 4 && !folder.empty(); ++level) {
      dirs.push_back((folder / "share" / "ftforce" / "robots").string());
      if (folder == folder.parent_path()) break;
      folder = folder.parent_path();
    }
  }
  // Last, the folder the library was built to find (the Debian package's): a program that
  // linked the static library and runs outside the install prefix still finds the files.
  const std::string fallback = FTFORCE_FALLBACK_ROBOTS_DIR;
  if (!fallback.empty() && std::find(dirs.begin(), dirs.end(), fallback) == dirs.end()) dirs.push_back(fallback);
  return dirs;
}

std::string robots_dir() {
  std::error_code ec;
  for (const std::string& dir : search_dirs()) {
    if (fs::is_directory(dir, ec)) return dir;
  }
  return {};
}

LocatedUrdf locate_urdf(const std::string& name, const std::string& base_dir) {
  if (name.empty()) throw std::runtime_error("the URDF name is empty");
  std::error_code ec;
  fs::path as_path(name);
  if (as_path.is_relative() && !base_dir.empty()) as_path = fs::path(base_dir) / as_path;
  // A path that exists is the user's file, whatever its name; the loader reports what is wrong with it.
  if (fs::exists(fs::symlink_status(as_path, ec))) return {as_path.string(), false, nullptr};
  std::string looked = "'" + as_path.string() + "'";
  const bool plain_name = fs::path(name).filename() == fs::path(name) && name != "." && name != "..";
  if (plain_name) {
    bool any_folder = false;
    for (const std::string& dir : search_dirs()) {
      if (!fs::is_directory(dir, ec)) continue;
      any_folder = true;
      const fs::path candidate = fs::path(dir) / name;
      if (fs::exists(candidate, ec)) return {candidate.string(), true, find_urdf_file(name)};
      looked += ", '" + candidate.string() + "'";
    }
    if (!any_folder) looked += " (and no bundled robot folder was found: set FTFORCE_ROBOTS_DIR)";
  }
  throw std::runtime_error("URDF '" + name + "' not found: looked at " + looked);
}

}  // namespace ftforce::bundled
