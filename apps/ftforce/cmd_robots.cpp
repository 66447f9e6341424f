// apps/ftforce/cmd_robots.cpp — `ftforce robots [--format table|json]`: the built-in models.
#include "cli_common.hpp"

#include "ftforce/robots.hpp"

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

std::string render_json() {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const std::string& name : robots::names()) {
    const Chain chain = robots::by_name(name);
    list.push_back({{"name", chain.name()},
                    {"dof", chain.dof()},
                    {"convention", convention_of(chain)},
                    {"has_inertials", chain.has_inertials()},
                    {"has_torque_limits", chain.has_torque_limits()},
                    {"description", chain.description()}});
  }
  nlohmann::ordered_json out;
  out["robots"] = list;
  return out.dump(2) + "\n";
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
  return out.str();
}

}  // namespace

void register_robots(CLI::App& app, CommandRunner& run) {
  auto options = std::make_shared<RobotsOptions>();
  CLI::App* sub = app.add_subcommand("robots", "List the built-in robot models");
  add_format_option(*sub, options->format);
  add_output_option(*sub, options->output);
  run.add(sub, [options] {
    const Format format = parse_format(options->format);
    write_output(options->output, format == Format::Json ? render_json() : render_table());
    return kExitOk;
  });
}

}  // namespace ftforce::cli
