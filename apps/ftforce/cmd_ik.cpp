// apps/ftforce/cmd_ik.cpp — `ftforce ik`: the joint values that put the robot's tool frame
// (its TCP) at given poses, by ftforce/ik.hpp. Room: ik's front end; no algorithm of its own.
//
//   ftforce ik --robot NAME | --urdf PATH_OR_BUNDLED_NAME [--base LINK] [--tip LINK]
//              (--pose X,Y,Z,QX,QY,QZ,QW | --poses FILE.csv) [--position-only]
//              [--seed-q Q1,...] [--deg] [--tool X,Y,Z[,R,P,Y]]
//              [--tolerance T] [--time-budget S] [--attempts N] [--seed S]
//              [--format table|csv|json] [--output PATH] [--threads T]
//
// Poses are in the base frame: position in m, a unit quaternion in ROS order (x, y, z, w);
// --position-only takes x,y,z and leaves the orientation free. The CSV input's header is
// x,y,z,qx,qy,qz,qw (x,y,z with --position-only). CSV output, one row per input pose in
// order: pose,status,q1..qn,position_error,orientation_error,iterations (q in rad, or deg
// for revolute joints with --deg; a pose not reached has empty q cells, its status and the
// best errors found; orientation_error is empty with --position-only). JSON: the same per
// pose with the target and the attempts, under the robot's name and the settings.
// A pose not reached is a row, not an error: the others are printed, the first three
// misses are named on stderr, exit 3. Bad input: one line on stderr, exit 2 (main).
#include "cli_common.hpp"

#include "ftforce/threads.hpp"
#include "ftforce/cartesian.hpp"
#include "ftforce/ik.hpp"
#include "ftforce/number.hpp"
#include "ftforce/report.hpp"

#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace ftforce::cli {
namespace {

struct IkCliOptions {
  RobotSource robot;
  std::string pose;
  std::string poses;
  bool position_only = false;
  std::string seed_q;
  bool degrees = false;
  std::string tool;
  std::string tolerance = "1e-9";
  std::string time_budget = "0.005";
  int attempts = 0;
  std::string seed = "1";
  std::string format = "table";
  std::string output;
  int threads = 0;
};

// A number of an option by the project's one reader (ftforce/number.hpp): finite, > 0 (or
// >= 0 with `zero_ok`).
double option_number(const std::string& text, const std::string& option, bool zero_ok) {
  const NumberText read = read_number(text);
  if (!read.ok) throw UsageError(option + " '" + text.substr(0, 80) + "' " + read.problem);
  if (!std::isfinite(read.value) || read.value < 0.0 || (!zero_ok && read.value == 0.0)) {
    throw UsageError(option + " '" + text.substr(0, 80) + "' must be a finite number " + (zero_ok ? ">= 0" : "> 0"));
  }
  return read.value;
}

double to_output(const Chain& chain, int joint, double value, bool degrees) {
  return degrees && chain.joint(joint).type == JointType::Revolute ? value * (180.0 / std::numbers::pi) : value;
}

// --tool X,Y,Z[,R,P,Y]: the TCP from the chain's tool frame (m; rpy in rad, or deg with --deg).
Chain with_tool_option(const Chain& chain, const std::string& text, bool degrees) {
  if (text.empty()) return chain;
  std::vector<double> v;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string token = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const NumberText read = read_number(token);
    if (!read.ok || !std::isfinite(read.value)) {
      throw UsageError("--tool value " + std::to_string(v.size() + 1) + " '" + token.substr(0, 80) + "' " +
                       (read.ok ? "is not a finite number" : read.problem));
    }
    v.push_back(read.value);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (v.size() != 3 && v.size() != 6) {
    throw UsageError("--tool has " + std::to_string(v.size()) + " values; give X,Y,Z or X,Y,Z,R,P,Y");
  }
  const double unit = degrees ? std::numbers::pi / 180.0 : 1.0;
  Tool tool;
  tool.offset = xyz_rpy(Eigen::Vector3d(v[0], v[1], v[2]),
                        v.size() == 6 ? Eigen::Vector3d(Eigen::Vector3d(v[3], v[4], v[5]) * unit)
                                      : Eigen::Vector3d(Eigen::Vector3d::Zero()));
  return chain.with_tool(tool);
}

struct Job {
  Chain chain;
  IkOptions options;
  std::vector<Transform> targets;
  std::vector<Eigen::VectorXd> seeds;  // empty: the middle of the joint ranges
  std::vector<IkResult> results;
};

template <typename Vector>
nlohmann::ordered_json json_vector(const Vector& v) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v[i] == 0.0 ? 0.0 : static_cast<double>(v[i]));
  return out;
}

std::string render_csv(const Job& job, bool degrees) {
  const int n = job.chain.dof();
  const bool pose = job.options.mode == IkMode::Pose;
  std::string out = "pose,status";
  for (int j = 1; j <= n; ++j) out += ",q" + std::to_string(j);
  out += ",position_error,orientation_error,iterations\n";
  for (std::size_t k = 0; k < job.results.size(); ++k) {
    const IkResult& r = job.results[k];
    out += std::to_string(k) + "," + to_string(r.status);
    for (int j = 0; j < n; ++j) {
      out += ",";
      if (r.status == IkStatus::Ok) out += report::exact_number(to_output(job.chain, j, r.q[j], degrees));
    }
    out += "," + report::exact_number(r.position_error) + ",";
    if (pose) out += report::exact_number(r.orientation_error);
    out += "," + std::to_string(r.iterations) + "\n";
  }
  return out;
}

std::string render_json(const Job& job, bool degrees) {
  const int n = job.chain.dof();
  const bool pose = job.options.mode == IkMode::Pose;
  nlohmann::ordered_json names = nlohmann::ordered_json::array();
  for (const Joint& joint : job.chain.joints()) names.push_back(joint.name);
  nlohmann::ordered_json doc;
  doc["robot"] = job.chain.name();
  doc["dof"] = n;
  doc["joint_names"] = names;
  doc["mode"] = to_string(job.options.mode);
  doc["unit"] = degrees ? "deg" : "rad";
  doc["position_tolerance"] = job.options.position_tolerance;
  doc["orientation_tolerance"] = pose ? nlohmann::ordered_json(job.options.orientation_tolerance) : nullptr;
  if (job.seeds.empty()) {
    doc["q_seed"] = "middle";
  } else {
    Eigen::VectorXd seed = job.seeds.front();
    for (int j = 0; j < n; ++j) seed[j] = to_output(job.chain, j, seed[j], degrees);
    doc["q_seed"] = json_vector(seed);
  }
  int reached = 0;
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < job.results.size(); ++k) {
    const IkResult& r = job.results[k];
    const Transform& t = job.targets[k];
    nlohmann::ordered_json row;
    row["pose"] = k;
    nlohmann::ordered_json target;
    target["position"] = json_vector(t.translation());
    if (pose) {
      const Eigen::Quaterniond q(t.linear());
      target["quaternion"] = json_vector(Eigen::Vector4d(q.x(), q.y(), q.z(), q.w()));
    }
    row["target"] = target;
    row["status"] = to_string(r.status);
    if (r.status == IkStatus::Ok) {
      ++reached;
      Eigen::VectorXd q = r.q;
      for (int j = 0; j < n; ++j) q[j] = to_output(job.chain, j, q[j], degrees);
      row["q"] = json_vector(q);
    } else {
      row["q"] = nullptr;
    }
    row["position_error"] = r.position_error;
    row["orientation_error"] = pose ? nlohmann::ordered_json(r.orientation_error) : nullptr;
    row["iterations"] = r.iterations;
    row["attempts"] = r.attempts;
    rows.push_back(row);
  }
  doc["reached"] = reached;
  doc["count"] = job.results.size();
  doc["results"] = rows;
  return doc.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

std::string scientific(double v) {
  std::ostringstream out;
  out << std::scientific << std::setprecision(1) << v;
  return out.str();
}

std::string render_table(const Job& job, bool degrees) {
  const int n = job.chain.dof();
  const bool pose = job.options.mode == IkMode::Pose;
  std::ostringstream out;
  out << "robot: " << job.chain.name() << " (" << n << (n == 1 ? " joint)\n" : " joints)\n");
  out << "target: " << (pose ? "pose (position and orientation)" : "position only (orientation free)")
      << ", tolerance " << job.options.position_tolerance << " m" << (pose ? ", " : "");
  if (pose) out << job.options.orientation_tolerance << " rad";
  out << "\nseed: ";
  if (job.seeds.empty()) {
    out << "the middle of the joint ranges";
  } else {
    for (int j = 0; j < n; ++j) out << (j ? ", " : "") << fixed(to_output(job.chain, j, job.seeds.front()[j], degrees));
  }
  out << "\njoints:";
  for (int j = 0; j < n; ++j) out << (j == 0 ? " " : ", ") << j + 1 << " " << job.chain.joint(j).name;
  out << "\n\n";
  out << std::setw(5) << "pose" << "  " << std::left << std::setw(12) << "status" << std::right;
  for (int j = 1; j <= n; ++j) out << std::setw(12) << ("q" + std::to_string(j));
  out << std::setw(11) << "pos_err" << std::setw(11) << "rot_err" << std::setw(7) << "iter" << "\n";
  out << std::setw(5) << "" << "  " << std::setw(12) << "";
  for (int j = 0; j < n; ++j) {
    const bool prismatic = job.chain.joint(j).type == JointType::Prismatic;
    out << std::setw(12) << (prismatic ? "[m]" : degrees ? "[deg]" : "[rad]");
  }
  out << std::setw(11) << "[m]" << std::setw(11) << (pose ? "[rad]" : "") << "\n";
  int reached = 0;
  for (std::size_t k = 0; k < job.results.size(); ++k) {
    const IkResult& r = job.results[k];
    out << std::setw(5) << k << "  " << std::left << std::setw(12) << to_string(r.status) << std::right;
    for (int j = 0; j < n; ++j) {
      out << std::setw(12) << (r.status == IkStatus::Ok ? fixed(to_output(job.chain, j, r.q[j], degrees)) : "-");
    }
    out << std::setw(11) << scientific(r.position_error) << std::setw(11) << (pose ? scientific(r.orientation_error) : "-")
        << std::setw(7) << r.iterations << "\n";
    reached += r.status == IkStatus::Ok ? 1 : 0;
  }
  out << "\n" << reached << " of " << job.results.size() << (job.results.size() == 1 ? " pose" : " poses")
      << " reached\n";
  return out.str();
}

int run_ik(const IkCliOptions& o) {
  if (o.pose.empty() == o.poses.empty()) throw UsageError("give exactly one of --pose, --poses");
  const double tolerance = option_number(o.tolerance, "--tolerance", false);
  const double time_budget = option_number(o.time_budget, "--time-budget", true);
  if (time_budget > 1e6) throw UsageError("--time-budget must be at most 1e6 s");
  if (o.attempts < 0) throw UsageError("--attempts must be >= 0");
  if (time_budget == 0.0 && o.attempts == 0) throw UsageError("--time-budget 0 needs --attempts N (N >= 1)");
  if (o.threads < 0) throw UsageError("--threads must be >= 1");
  if (o.threads > 0) {
    try {
      (void)check_threads(o.threads, "--threads");  // the one budget of every front end
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
  }
  Job job{with_tool_option(resolve_robot(o.robot), o.tool, o.degrees), {}, {}, {}, {}};
  job.options.mode = o.position_only ? IkMode::Position : IkMode::Pose;
  job.options.position_tolerance = tolerance;
  job.options.orientation_tolerance = tolerance;
  job.options.time_budget = time_budget;
  job.options.max_attempts = o.attempts;
  {
    std::uint64_t seed = 0;
    const auto [end, error] = std::from_chars(o.seed.data(), o.seed.data() + o.seed.size(), seed);
    if (o.seed.empty() || error != std::errc() || end != o.seed.data() + o.seed.size()) {
      throw UsageError("--seed '" + o.seed.substr(0, 80) + "' is not a whole number in 0..18446744073709551615");
    }
    job.options.seed = seed;
  }
  if (!o.pose.empty()) {
    job.targets.push_back(cartesian::parse_pose(o.pose, o.position_only, "--pose"));
  } else {
    cartesian::PoseCsvFormat format;
    format.orientation_required = !o.position_only;
    format.orientation_allowed = !o.position_only;
    try {
      job.targets = cartesian::read_pose_csv(o.poses, format).poses;
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--poses ") + e.what());
    }
  }
  if (!o.seed_q.empty()) {
    const Eigen::VectorXd seed = parse_joint_values(o.seed_q, job.chain, o.degrees, "--seed-q");
    job.seeds.push_back(seed);
  }
  job.results = cartesian::solve_all(job.chain, job.options, job.targets, job.seeds, o.threads);
  const std::string text =
      o.format == "json" ? render_json(job, o.degrees) : o.format == "csv" ? render_csv(job, o.degrees)
                                                                           : render_table(job, o.degrees);
  write_output(o.output, text);
  int missed = 0;
  for (std::size_t k = 0; k < job.results.size(); ++k) {
    const IkResult& r = job.results[k];
    if (r.status == IkStatus::Ok) continue;
    if (++missed <= 3) {
      std::ostringstream line;
      line << "ftforce: pose " << k << ": " << to_string(r.status) << " (best position error "
           << scientific(r.position_error) << " m";
      if (job.options.mode == IkMode::Pose) line << ", orientation error " << scientific(r.orientation_error) << " rad";
      line << (r.beyond_reach ? "; beyond the arm's reach" : "") << ")\n";
      std::cerr << line.str();
    }
  }
  if (missed > 3) std::cerr << "ftforce: ... " << missed - 3 << " more poses not reached\n";
  return missed > 0 ? kExitFailed : kExitOk;
}

}  // namespace

void register_ik(CLI::App& app, CommandRunner& run) {
  auto options = std::make_shared<IkCliOptions>();
  CLI::App* sub = app.add_subcommand("ik", "Inverse kinematics: the joint values that put the tool at given poses");
  add_robot_options(*sub, options->robot);
  sub->add_option("--pose", options->pose,
                  "Target in the base frame: position (m) and unit quaternion in ROS order (x, y, z, w)")
      ->type_name("X,Y,Z,QX,QY,QZ,QW")
      ->allow_extra_args(false);
  sub->add_option("--poses", options->poses, "CSV of targets: header x,y,z,qx,qy,qz,qw (x,y,z with --position-only)")
      ->type_name("FILE.csv");
  sub->add_flag("--position-only", options->position_only, "Reach the position only; the orientation is free");
  sub->add_option("--seed-q", options->seed_q, "Start from these joint values (default: the middle of the joint ranges)")
      ->type_name("Q1,Q2,...")
      ->allow_extra_args(false);
  sub->add_flag("--deg", options->degrees, "Revolute joint values (in --seed-q and the output) and --tool's R,P,Y in degrees");
  sub->add_option("--tool", options->tool,
                  "TCP from the robot's tool frame: X,Y,Z (m) and optionally R,P,Y (rad; fixed axes X-Y-Z as URDF)")
      ->type_name("X,Y,Z[,R,P,Y]")
      ->allow_extra_args(false);
  sub->add_option("--tolerance", options->tolerance, "Reached when within this of the target, in m and in rad")
      ->capture_default_str()
      ->type_name("T");
  sub->add_option("--time-budget", options->time_budget, "Wall time per pose, s (0: no limit, then --attempts)")
      ->capture_default_str()
      ->type_name("S");
  sub->add_option("--attempts", options->attempts, "Attempts per pose, the seeded one and random restarts (0: as the time allows)")
      ->capture_default_str()
      ->type_name("N");
  sub->add_option("--seed", options->seed, "Seed of the random restarts")->capture_default_str()->type_name("S");
  add_format_option(*sub, options->format, {"table", "csv", "json"});
  add_output_option(*sub, options->output);
  sub->add_option("--threads", options->threads, "Worker threads (default: the machine's cores)")
      ->check(CLI::Range(1, 4096))
      ->type_name("T");
  run.add(sub, [options] { return run_ik(*options); });
}

}  // namespace ftforce::cli
