// cartesian.cpp — Cartesian poses as text and CSV, and batches of IK solves (see
// cartesian.hpp). Room: ik; reads ik, number, input.
#include "ftforce/cartesian.hpp"
#include "ftforce/threads.hpp"

#include "ftforce/input.hpp"
#include "ftforce/number.hpp"
#include "csv_fields.hpp"
#include "text.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace ftforce::cartesian {
namespace {

[[noreturn]] void bad(const std::string& message) { throw std::invalid_argument(message); }

using detail::split_fields;
using detail::trim_field;
using detail::finite_field;

const char* const kNames[] = {"x", "y", "z", "qx", "qy", "qz", "qw"};

}  // namespace

Eigen::Quaterniond unit_quaternion(double x, double y, double z, double w, const std::string& where) {
  const Eigen::Quaterniond q(w, x, y, z);
  const double norm = q.norm();
  if (!std::isfinite(norm) || std::abs(norm - 1.0) > kQuaternionNormTolerance) {
    std::ostringstream text;
    text.precision(6);
    text << where << " is not a unit quaternion (norm " << norm << "; give qx, qy, qz, qw with norm 1)";
    bad(text.str());
  }
  return q.normalized();
}

Transform pose(const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation) {
  Transform t = Transform::Identity();
  t.linear() = orientation.toRotationMatrix();
  t.translation() = position;
  return t;
}

Transform parse_pose(const std::string& text, bool position_only, const std::string& option) {
  const std::size_t width = position_only ? 3 : 7;
  const std::string expected = position_only ? "x,y,z" : "x,y,z,qx,qy,qz,qw";
  if (trim_field(text).empty()) bad(option + " is empty; give " + expected);
  const std::vector<std::string> cells = split_fields(text, ',');
  if (cells.size() != width) {
    bad(option + " has " + std::to_string(cells.size()) + (cells.size() == 1 ? " value" : " values") + "; give " +
        expected + (position_only ? " (--position-only)" : " (or x,y,z with --position-only)"));
  }
  double v[7] = {0, 0, 0, 0, 0, 0, 1};
  for (std::size_t i = 0; i < width; ++i) v[i] = finite_field(cells[i], option + " " + kNames[i]);
  const Eigen::Quaterniond q =
      position_only ? Eigen::Quaterniond::Identity() : unit_quaternion(v[3], v[4], v[5], v[6], option + " qx,qy,qz,qw");
  return pose(Eigen::Vector3d(v[0], v[1], v[2]), q);
}

PoseRows parse_pose_csv(std::istream& in, const std::string& name, const PoseCsvFormat& format) {
  PoseRows rows;
  std::string line;
  int line_number = 0;
  bool header = false;
  std::size_t width = 0;
  const std::string shown = detail::in_quotes(name);
  while (std::getline(in, line)) {
    ++line_number;
    const std::string where = shown + ":" + std::to_string(line_number);
    if (trim_field(line).empty()) continue;
    const std::vector<std::string> cells = split_fields(line, ',');
    if (!header) {
      std::string got;
      for (std::size_t i = 0; i < cells.size(); ++i) got += (i ? "," : "") + trim_field(cells[i]);
      rows.has_t = !cells.empty() && trim_field(cells[0]) == "t";
      const std::string lead = rows.has_t ? "t," : "";
      if (got == lead + "x,y,z,qx,qy,qz,qw") {
        rows.has_orientation = true;
      } else if (got != lead + "x,y,z") {
        std::string expected = format.orientation_required ? "x,y,z,qx,qy,qz,qw"
                               : format.orientation_allowed ? "x,y,z or x,y,z,qx,qy,qz,qw"
                                                            : "x,y,z";
        bad(where + ": the header must be " + expected + (format.allow_t ? " (optionally with a first column t)" : "") +
            ", got " + detail::in_quotes(got));
      }
      if (rows.has_t && !format.allow_t) bad(where + ": a column t is not taken here; the header must start with x");
      if (rows.has_orientation && !format.orientation_allowed) {
        bad(where + ": the orientation columns qx,qy,qz,qw are not used with --position-only; drop them or the flag");
      }
      if (!rows.has_orientation && format.orientation_required) {
        bad(where + ": no orientation columns qx,qy,qz,qw (give them, or ask for position-only targets)");
      }
      width = cells.size();
      header = true;
      continue;
    }
    if (cells.size() != width) {
      bad(where + ": " + std::to_string(cells.size()) + " values, the header has " + std::to_string(width));
    }
    std::size_t c = 0;
    if (rows.has_t) rows.t.push_back(finite_field(cells[c++], where + ": t"));
    double v[7] = {0, 0, 0, 0, 0, 0, 1};
    const std::size_t values = rows.has_orientation ? 7 : 3;
    for (std::size_t i = 0; i < values; ++i) v[i] = finite_field(cells[c++], where + ": " + kNames[i]);
    const Eigen::Quaterniond q = rows.has_orientation ? unit_quaternion(v[3], v[4], v[5], v[6], where + ": qx,qy,qz,qw")
                                                      : Eigen::Quaterniond::Identity();
    rows.poses.push_back(pose(Eigen::Vector3d(v[0], v[1], v[2]), q));
    rows.values.push_back({v[0], v[1], v[2], v[3], v[4], v[5], v[6]});
  }
  if (in.bad()) bad(shown + ": read error");
  if (!header) bad(shown + ": the file is empty (it needs a header x,y,z,...)");
  if (rows.poses.empty()) bad(shown + ": no poses after the header");
  return rows;
}

PoseRows read_pose_csv(const std::string& file, const PoseCsvFormat& format) {
  std::string text;
  try {
    text = read_input_file(file);
  } catch (const InputError& e) {
    bad(detail::in_quotes(file) + ": " + e.what());
  }
  std::istringstream in(text);
  return parse_pose_csv(in, file, format);
}

std::vector<IkResult> solve_all(const Chain& chain, const IkOptions& options, const std::vector<Transform>& targets,
                                const std::vector<Eigen::VectorXd>& seeds, int threads,
                                const std::atomic<bool>* stop) {
  if (seeds.size() > 1 && seeds.size() != targets.size()) {
    bad("solve_all: " + std::to_string(seeds.size()) + " seeds for " + std::to_string(targets.size()) +
        " targets (give one per target, one for all, or none)");
  }
  for (const Eigen::VectorXd& seed : seeds) {
    if (seed.size() != chain.dof()) {
      bad("a seed has " + std::to_string(seed.size()) + " values; robot " + detail::in_quotes(chain.name()) + " has " +
          std::to_string(chain.dof()) + (chain.dof() == 1 ? " joint" : " joints"));
    }
    if (!seed.allFinite()) bad("a seed has a value that is not finite");
  }
  const IkSolver prototype(chain, options);  // checks the options once, before any thread starts
  std::vector<IkResult> results(targets.size());
  int workers = threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency());
  workers = std::clamp(workers, 1, static_cast<int>(std::max<std::size_t>(1, targets.size())));
  std::atomic<std::size_t> next{0};
  std::atomic<bool> abandon{false};  // set when a worker cannot start: the started ones return
  const auto work = [&] {
    IkSolver ik = prototype;
    while (!abandon.load(std::memory_order_relaxed)) {
      const std::size_t k = next.fetch_add(1, std::memory_order_relaxed);
      if (k >= targets.size()) return;
      IkResult& r = results[k];
      if (stop != nullptr && stop->load(std::memory_order_relaxed)) {
        r = IkResult{};
        continue;
      }
      if (seeds.empty()) {
        ik.solve(targets[k], r);
      } else {
        ik.solve(targets[k], seeds[seeds.size() == 1 ? 0 : k], r);
      }
    }
  };
  // The project's one way to start workers (ftforce/threads.hpp): a thread the system will not
  // give is a ThreadStartError, never std::terminate, and workers take no signals.
  std::vector<std::thread> pool;
  start_workers(pool, workers - 1, [&](int) { work(); }, [&] { abandon = true; });
  work();
  for (std::thread& t : pool) t.join();
  return results;
}

}  // namespace ftforce::cartesian
