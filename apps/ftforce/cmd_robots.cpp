// apps/ftforce/cmd_robots.cpp — `ftforce robots [--format table|json]`: the built-in models,
// then each one's joints (numbers, names, types, position and torque limits), then the bundled
// URDF files (bundled.hpp) with the arm each holds, loaded to count its joints.
#include "cli_common.hpp"

#include "ftforce/bundled.hpp"
#include "ftforce/robots.hpp"
#include "ftforce/urdf.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <memory>
#include <sstream>

namespace ftforce::cli {
namespace {

struct RobotsOptions {
  std::string format = "table";
  std::string output;
};

bool is_identity_rotation(const Transform& t) { return (t.linear() - Eigen::Matrix3d::Identity()).norm() < 1e-12; }
bool is_pure_z_translation(const Transform& t) {
  return is_identity_rotation(t) && std::abs(t.translation().x()) < 1e-12 && std::abs(t.translation().y()) < 1e-12;
}
bool is_z_rotation(const Transform& t) {
  return t.translation().norm() < 1e-12 && std::abs(t.linear()(2, 2) - 1.0) < 1e-12;
}

// Which DH convention the joint placements have. The Chain does not record the table it was
// built from, so this reads the structure dh_joint gives: standard DH puts nothing but a
// fixed Rz before each joint (the motion frame is the previous DH frame), modified DH puts
// nothing but Tz(d) after it (the motion frame is the joint's own DH frame). A chain of
// either shape is called so ("standard" when both fit); anything else is "none".
std::string convention_of(const Chain& chain) {
  const auto& joints = chain.joints();
  if (std::all_of(joints.begin(), joints.end(), [](const Joint& j) { return is_z_rotation(j.before); })) {
    return to_string(DhConvention::Standard);
  }
  if (std::all_of(joints.begin(), joints.end(), [](const Joint& j) { return is_pure_z_translation(j.after); })) {
    return to_string(DhConvention::Modified);
  }
  return "none";
}

// A limit for output: null (JSON) or "none" (table) where the model has no bound.
nlohmann::ordered_json limit_json(double value) {
  return std::isfinite(value) ? nlohmann::ordered_json(value) : nlohmann::ordered_json(nullptr);
}
std::string limit_text(double value) {
  if (!std::isfinite(value)) return "none";
  std::ostringstream out;
  out << std::setprecision(6) << value;
  return out.str();
}

// Joint numbers (1-based), names, types and limits: the names scenario files may use.
nlohmann::ordered_json joints_json(const Chain& chain) {
  nlohmann::ordered_json joints = nlohmann::ordered_json::array();
  for (int i = 0; i < chain.dof(); ++i) {
    const Joint& j = chain.joint(i);
    joints.push_back({{"number", i + 1},
                      {"name", j.name},
                      {"type", j.type == JointType::Revolute ? "revolute" : "prismatic"},
                      {"q_min", limit_json(j.q_min)},
                      {"q_max", limit_json(j.q_max)},
                      {"torque_min", limit_json(j.torque_min)},
                      {"torque_max", limit_json(j.torque_max)}});
  }
  return joints;
}

std::string joints_table(const Chain& chain) {
  std::ostringstream out;
  out << "\njoints of " << chain.name() << " (q in rad for revolute, m for prismatic; torque in N m, N for prismatic)\n";
  out << std::left << std::setw(4) << "#" << std::setw(22) << "name" << std::setw(11) << "type" << std::right
      << std::setw(11) << "q_min" << std::setw(11) << "q_max" << std::setw(13) << "torque_min" << std::setw(13)
      << "torque_max" << "\n";
  for (int i = 0; i < chain.dof(); ++i) {
    const Joint& j = chain.joint(i);
    out << std::left << std::setw(4) << (i + 1) << std::setw(22) << j.name << std::setw(11)
        << (j.type == JointType::Revolute ? "revolute" : "prismatic") << std::right << std::setw(11)
        << limit_text(j.q_min) << std::setw(11) << limit_text(j.q_max) << std::setw(13) << limit_text(j.torque_min)
        << std::setw(13) << limit_text(j.torque_max) << "\n";
  }
  return out.str();
}

// A bundled file as listed: its entry, the folder it was found in, and its joint count
// (0 with `problem` set when it is missing or does not load).
struct BundledListing {
  const bundled::UrdfFile* entry;
  int dof = 0;
  std::string problem;
};

std::vector<BundledListing> list_bundled(const std::string& dir) {
  std::vector<BundledListing> listing;
  for (const bundled::UrdfFile& entry : bundled::urdf_files()) {
    BundledListing row{&entry, 0, {}};
    try {
      if (dir.empty()) throw std::runtime_error("no bundled robot folder found");
      row.dof = urdf::load_file(dir + "/" + entry.file, {entry.base_link, entry.tip_link}).chain.dof();
    } catch (const std::exception& e) {
      row.problem = e.what();
    }
    listing.push_back(std::move(row));
  }
  return listing;
}

std::string render_json() {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const std::string& name : robots::names()) {
    const Chain chain = robots::by_name(name);
    list.push_back({{"name", chain.name()},
                    {"dof", chain.dof()},
                    {"convention", convention_of(chain)},
                    {"has_inertials", chain.has_inertials()},
                    {"has_torque_limits", chain.has_torque_limits()},
                    {"description", chain.description()},
                    {"joints", joints_json(chain)}});
  }
  const std::string dir = bundled::robots_dir();
  nlohmann::ordered_json files = nlohmann::ordered_json::array();
  for (const BundledListing& row : list_bundled(dir)) {
    nlohmann::ordered_json item = {{"file", row.entry->file},
                                   {"robot", row.entry->robot},
                                   {"dof", row.dof},
                                   {"base", row.entry->base_link},
                                   {"tip", row.entry->tip_link}};
    if (!row.problem.empty()) item["problem"] = row.problem;
    files.push_back(item);
  }
  nlohmann::ordered_json out;
  out["robots"] = list;
  out["urdf_folder"] = dir.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(dir);
  out["urdf_files"] = files;
  return out.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

std::string render_table() {
  std::ostringstream out;
  out << std::left << std::setw(10) << "name" << std::setw(5) << "dof" << std::setw(12) << "convention"
      << std::setw(11) << "inertials" << std::setw(15) << "torque limits"
      << "description\n";
  for (const std::string& name : robots::names()) {
    const Chain chain = robots::by_name(name);
    out << std::left << std::setw(10) << chain.name() << std::setw(5) << chain.dof() << std::setw(12)
        << convention_of(chain) << std::setw(11) << (chain.has_inertials() ? "yes" : "no") << std::setw(15)
        << (chain.has_torque_limits() ? "yes" : "no") << chain.description() << "\n";
  }
  for (const std::string& name : robots::names()) out << joints_table(robots::by_name(name));
  const std::string dir = bundled::robots_dir();
  out << "\nbundled URDF files (--urdf FILE, or robot: {urdf: FILE} in a scenario), in "
      << (dir.empty() ? "no folder: none found (set FTFORCE_ROBOTS_DIR)" : dir) << "\n";
  out << std::left << std::setw(38) << "file" << std::setw(5) << "dof" << std::setw(36) << "base -> tip"
      << "robot\n";
  for (const BundledListing& row : list_bundled(dir)) {
    out << std::left << std::setw(38) << row.entry->file << std::setw(5)
        << (row.problem.empty() ? std::to_string(row.dof) : "-") << std::setw(36)
        << (row.entry->base_link + " -> " + row.entry->tip_link) << row.entry->robot;
    if (!row.problem.empty()) out << " (cannot be loaded: " << one_line(row.problem) << ")";
    out << "\n";
  }
  return out.str();
}

}  // namespace

void register_robots(CLI::App& app, CommandRunner& run) {
  auto options = std::make_shared<RobotsOptions>();
  CLI::App* sub = app.add_subcommand("robots", "List the built-in robot models and the bundled URDF files");
  add_format_option(*sub, options->format);
  add_output_option(*sub, options->output);
  run.add(sub, [options] {
    const Format format = parse_format(options->format);
    write_output(options->output, format == Format::Json ? render_json() : render_table());
    return kExitOk;
  });
}

}  // namespace ftforce::cli
