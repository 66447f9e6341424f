// examples/consumer/robot_files.cpp — a program outside the install prefix loads a bundled
// URDF by its name and prints where the library found the robot folder, after the folders it
// searches (room: pkg; built and run by tests/consumer.cmake against the installed package).
#include <ftforce/ftforce.hpp>

#include <cstdio>
#include <exception>
#include <string>

int main() {
  std::printf("searched:");
  for (const std::string& dir : ftforce::bundled::search_dirs()) std::printf(" '%s'", dir.c_str());
  std::printf("\n");
  try {
    const ftforce::urdf::LoadReport report = ftforce::urdf::load_named("ur-noetic_ur5e.urdf");
    std::printf("robot folder: %s\nur-noetic_ur5e.urdf: %d joints, %s -> %s\n", ftforce::bundled::robots_dir().c_str(),
                report.chain.dof(), report.base_link.c_str(), report.tip_link.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "robot_files: error: %s\n", e.what());
    return 1;
  }
}
