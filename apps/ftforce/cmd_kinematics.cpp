// apps/ftforce/cmd_kinematics.cpp — `ftforce kinematics`: the tool pose, the geometric
// Jacobian and the gravity torque of a robot at one joint vector.
//
//   ftforce kinematics --robot NAME | --urdf PATH_OR_BUNDLED_NAME [--base LINK] [--tip LINK]
//                      --q Q1,Q2,... [--deg] [--frame base|tool]
//                      [--format table|json] [--output PATH]
//
// JSON (keys fixed; q always in rad / m):
//   {"robot", "dof", "frame", "q", "joint_names",
//    "tool_pose": {"position": [x, y, z], "rotation": [[3], [3], [3]]},   (base frame)
//    "jacobian": [6 rows of dof numbers, rows vx vy vz wx wy wz, in `frame`],
//    "gravity_torque": [dof numbers] or null when the model has no link inertials}
#include "cli_common.hpp"

#include "ftforce/kinematics.hpp"

#include <nlohmann/json.hpp>

#include <iomanip>
#include <memory>
#include <optional>
#include <sstream>

namespace ftforce::cli {
namespace {

struct KinematicsOptions {
  RobotSource robot;
  std::string q;
  bool degrees = false;
  std::string frame = "tool";
  std::string format = "table";
  std::string output;
};

struct KinematicsResult {
  Eigen::VectorXd q;
  Frame frame = Frame::Tool;
  Transform tool = Transform::Identity();
  Jacobian jacobian;
  std::optional<JointVector> gravity;  ///< empty when the model has no inertials
};

KinematicsResult compute(const Chain& chain, const Eigen::VectorXd& q, Frame frame) {
  KinematicsResult r;
  r.q = q;
  r.frame = frame;
  r.tool = tool_pose(chain, q);
  r.jacobian = jacobian(chain, q, frame);
  if (chain.has_inertials()) r.gravity = gravity_torque(chain, q);
  return r;
}

template <typename Vector>
nlohmann::ordered_json json_vector(const Vector& v) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v[i] == 0.0 ? 0.0 : static_cast<double>(v[i]));  // no -0
  return out;
}

template <typename Matrix>
nlohmann::ordered_json json_rows(const Matrix& m) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) out.push_back(json_vector(m.row(r)));
  return out;
}

std::string render_json(const Chain& chain, const KinematicsResult& r) {
  nlohmann::ordered_json names = nlohmann::ordered_json::array();
  for (const Joint& joint : chain.joints()) names.push_back(joint.name);
  nlohmann::ordered_json out;
  out["robot"] = chain.name();
  out["dof"] = chain.dof();
  out["frame"] = to_string(r.frame);
  out["q"] = json_vector(r.q);
  out["joint_names"] = names;
  out["tool_pose"] = {{"position", json_vector(r.tool.translation())}, {"rotation", json_rows(r.tool.linear())}};
  out["jacobian"] = json_rows(r.jacobian);
  out["gravity_torque"] = r.gravity ? json_vector(*r.gravity) : nlohmann::ordered_json(nullptr);
  // A URDF's robot and joint names need not be UTF-8: invalid bytes become U+FFFD (the
  // default handler would throw type_error 316).
  return out.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

// One table row: a label column, then right-aligned numbers.
template <typename Vector>
void table_row(std::ostringstream& out, const std::string& label, const Vector& v, int digits = 6) {
  out << "  " << std::left << std::setw(8) << label << std::right;
  for (Eigen::Index i = 0; i < v.size(); ++i) out << std::setw(12) << fixed(v[i], digits);
  out << "\n";
}

std::string render_table(const Chain& chain, const KinematicsResult& r) {
  bool prismatic = false;
  for (const Joint& joint : chain.joints()) prismatic = prismatic || joint.type == JointType::Prismatic;
  const std::string per_joint = prismatic ? " (prismatic joints: m, N)" : "";

  std::ostringstream out;
  out << "robot: " << chain.name() << " (" << chain.dof() << (chain.dof() == 1 ? " joint)\n" : " joints)\n");
  out << "frame: " << to_string(r.frame)
      << (r.frame == Frame::Tool ? " (Jacobian in the tool axes)" : " (Jacobian in the base axes)") << "\n\n";

  // Columns are joint numbers (names such as panda_joint1 do not fit a column); the
  // names are listed whole, once.
  out << "joints:";
  for (int i = 0; i < chain.dof(); ++i) out << (i == 0 ? " " : ", ") << i + 1 << " " << chain.joint(i).name;
  out << "\n\n";
  out << "joint values q [rad]" << per_joint << "\n";
  out << "  " << std::setw(8) << "joint" << std::right;
  for (int i = 0; i < chain.dof(); ++i) out << std::setw(12) << i + 1;
  out << "\n";
  table_row(out, "q", r.q);
  out << "\n";

  out << "tool pose (base frame)\n";
  table_row(out, "p [m]", r.tool.translation());
  for (int row = 0; row < 3; ++row) table_row(out, row == 0 ? "R" : "", r.tool.linear().row(row));
  out << "\n";

  out << "Jacobian (6 x " << chain.dof() << ", " << to_string(r.frame)
      << " frame, reference point the tool origin; rows v [m/rad], w [rad/rad])" << per_joint << "\n";
  static const char* const kRows[] = {"vx", "vy", "vz", "wx", "wy", "wz"};
  for (int row = 0; row < 6; ++row) table_row(out, kRows[row], r.jacobian.row(row));
  out << "\n";

  if (r.gravity) {
    out << "gravity torque [N m]" << per_joint << "\n";
    table_row(out, "G", *r.gravity, 4);
  } else {
    out << "gravity torque: n/a (the model has no link inertials)\n";
  }
  return out.str();
}

}  // namespace

void register_kinematics(CLI::App& app, CommandRunner& run) {
  auto options = std::make_shared<KinematicsOptions>();
  CLI::App* sub =
      app.add_subcommand("kinematics", "Tool pose, geometric Jacobian and gravity torque at one joint vector");
  add_robot_options(*sub, options->robot);
  sub->add_option("--q", options->q, "Joint values, comma-separated (rad / m; see --deg)")
      ->required()
      ->type_name("Q1,Q2,...")
      ->allow_extra_args(false);
  sub->add_flag("--deg", options->degrees, "Revolute joint values in --q are in degrees");
  add_frame_option(*sub, options->frame);
  add_format_option(*sub, options->format);
  add_output_option(*sub, options->output);
  run.add(sub, [options] {
    const Chain chain = resolve_robot(options->robot);
    const Eigen::VectorXd q = parse_joint_values(options->q, chain, options->degrees);
    const Frame frame = parse_frame(options->frame);
    const Format format = parse_format(options->format);
    const KinematicsResult result = compute(chain, q, frame);
    write_output(options->output, format == Format::Json ? render_json(chain, result) : render_table(chain, result));
    return kExitOk;
  });
}

}  // namespace ftforce::cli
