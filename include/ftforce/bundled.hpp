// ftforce/bundled.hpp — the robot files that ship with ftforce (the URDF files of robots/):
// what each holds, where they are found at run time, and how a URDF name is resolved.
// Room: model layer (files only): no parsing here, urdf.hpp reads what this finds.
//
// Where the bundled folder is: the folder named by the environment variable
// FTFORCE_ROBOTS_DIR when it is set, then `share/ftforce/robots` in the folder of the
// binary that runs this code (the executable, or the shared object it is linked into) or
// in one of its four parent folders, nearest first, and last the folder the library was
// built for (FTFORCE_FALLBACK_ROBOTS_DIR, by default the Debian package's
// /usr/share/ftforce/robots). So an installed `P/bin/ftforce` finds `P/share/ftforce/robots`,
// a Python module in `P/lib/python3/dist-packages/ftforce/` finds the same, a program
// anywhere that links `P/lib/libftforce.so` finds it from the library's own place, and a
// binary of a build folder finds `build/share/ftforce/robots`, which the build links to the
// source tree's robots/. A program that links the static library and runs outside the
// prefix finds the package's folder, or the one FTFORCE_ROBOTS_DIR names.
#pragma once

#include <string>
#include <vector>

namespace ftforce::bundled {

/// One bundled URDF file and the serial chain of its arm.
struct UrdfFile {
  std::string file;       ///< file name in the bundled folder, e.g. "ur-noetic_ur5e.urdf"
  std::string robot;      ///< what it models, e.g. "UR5e"
  std::string base_link;  ///< the arm's base link (the default when a scenario names the file)
  std::string tip_link;   ///< the arm's tip link (the default when a scenario names the file)
};

/// Every bundled URDF file, in listing order (robots/README.md has their sources and licences).
[[nodiscard]] const std::vector<UrdfFile>& urdf_files();
/// The entry for a bundled file name, or nullptr.
[[nodiscard]] const UrdfFile* find_urdf_file(const std::string& file_name);

/// The folders that may hold the bundled files, in search order (existing or not).
[[nodiscard]] std::vector<std::string> search_dirs();
/// The first of search_dirs() that exists, or "" when none does.
[[nodiscard]] std::string robots_dir();

/// A URDF name resolved to a file.
struct LocatedUrdf {
  std::string path;                 ///< the file to open
  bool in_bundled_folder = false;   ///< found in a bundled folder, not as a path
  const UrdfFile* entry = nullptr;  ///< its table entry, when found in a bundled folder and listed
};

/// Resolves `name` as a URDF file: first as a path (a relative one against `base_dir`, the
/// working folder when empty), then, when `name` is a plain file name, in the bundled
/// folders. Throws std::runtime_error listing every place it looked when nothing is there.
[[nodiscard]] LocatedUrdf locate_urdf(const std::string& name, const std::string& base_dir = "");

}  // namespace ftforce::bundled
