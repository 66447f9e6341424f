// urdf.cpp — a serial Chain from URDF through urdfdom (see urdf.hpp for the rules).
#include "ftforce/urdf.hpp"

#include "ftforce/input.hpp"
#include "suggest.hpp"
#include "text.hpp"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <locale>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <utility>

namespace ftforce::urdf {
namespace {

using LinkPtr = ::urdf::LinkConstSharedPtr;
using JointPtr = ::urdf::JointConstSharedPtr;

// ---- messages -------------------------------------------------------------------------------

using detail::in_quotes;
using detail::printable;

// The whole message is escaped: names also reach it unquoted (lists of links and joints).
[[noreturn]] void fail_read(const std::string& source, const std::string& what) {
  throw std::runtime_error(printable(source + ": " + what));
}

[[noreturn]] void fail_model(const std::string& source, const std::string& what) {
  throw std::invalid_argument(printable(source + ": " + what));
}

std::string join(const std::vector<std::string>& items, const std::string& sep = ", ") {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : sep) + item;
  return out;
}

std::string format_double(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

// "(did you mean: a, b)" from the closest link names, or a short list of the links.
std::string suggest_links(const ::urdf::ModelInterface& model, const std::string& name) {
  std::vector<std::pair<std::size_t, std::string>> scored;
  for (const auto& [link_name, link] : model.links_) {
    if (name.size() > detail::kEchoLimit) break;  // no typo is that long (and it would take seconds)
    scored.emplace_back(detail::edit_distance(name, link_name), link_name);
  }
  std::sort(scored.begin(), scored.end());
  const std::size_t close = std::max<std::size_t>(2, name.size() / 3);
  std::vector<std::string> near;
  for (const auto& [distance, link_name] : scored) {
    if (distance <= close && near.size() < 5) near.push_back(link_name);
  }
  if (!near.empty()) return " (did you mean: " + join(near) + "?)";
  std::vector<std::string> all;
  for (const auto& [link_name, link] : model.links_) {
    if (all.size() == 12) {
      all.push_back("... " + std::to_string(model.links_.size()) + " links in all");
      break;
    }
    all.push_back(link_name);
  }
  return " (links: " + join(all) + ")";
}

// ---- parsing --------------------------------------------------------------------------------

// Collects what urdfdom logs through console_bridge instead of printing it.
class CaptureOutput final : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      errors.push_back(text);
    } else if (level == console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      warnings.push_back(text);
    }
  }
  std::vector<std::string> errors;
  std::vector<std::string> warnings;
};

struct Parsed {
  ::urdf::ModelInterfaceSharedPtr model;
  std::set<std::string> joints_without_limit;  // revolute/prismatic joints given no <limit>
  std::vector<std::string> parser_warnings;    // what urdfdom logged as warnings
};

// urdfdom (Debian's 3.0) builds some messages with an attribute value in them ("Inertial:
// mass [...] is not a float", "Unable to parse component [...] to a double") and hands
// that text to console_bridge as the printf format: a '%' there reads, and "%n" writes,
// through garbage pointers. So no attribute value with a '%' reaches urdfdom.
void refuse_percent_signs(const TiXmlDocument& document, const std::string& source) {
  std::vector<const TiXmlElement*> pending;  // depth first, in document order
  const auto push_children = [&pending](const TiXmlNode& parent) {
    const std::size_t first = pending.size();
    for (const TiXmlElement* e = parent.FirstChildElement(); e != nullptr; e = e->NextSiblingElement()) {
      pending.push_back(e);
    }
    std::reverse(pending.begin() + static_cast<std::ptrdiff_t>(first), pending.end());
  };
  push_children(document);
  while (!pending.empty()) {
    const TiXmlElement* element = pending.back();
    pending.pop_back();
    for (const TiXmlAttribute* a = element->FirstAttribute(); a != nullptr; a = a->Next()) {
      if (std::string_view(a->Value()).find('%') == std::string_view::npos) continue;
      fail_read(source, "attribute " + in_quotes(a->Name()) + " of <" + element->ValueStr() + "> (line " +
                            std::to_string(a->Row() > 0 ? a->Row() : element->Row()) +
                            ") contains '%'; refused, because urdfdom would use it as a printf format");
    }
    push_children(*element);
  }
}

// A <mass> must be a finite number >= 0. urdfdom accepts a negative one, and one it cannot
// read ("nan", "inf", "1e999") it logs and then keeps as 0 kg. Read as urdfdom reads it
// (the classic locale, the whole text), so that the numbers it accepts are the same.
void check_masses(const TiXmlElement& robot, const std::string& source) {
  for (const TiXmlElement* link = robot.FirstChildElement("link"); link != nullptr;
       link = link->NextSiblingElement("link")) {
    const TiXmlElement* inertial = link->FirstChildElement("inertial");
    const TiXmlElement* mass = inertial != nullptr ? inertial->FirstChildElement("mass") : nullptr;
    const char* value = mass != nullptr ? mass->Attribute("value") : nullptr;
    if (value == nullptr) continue;
    const char* name = link->Attribute("name");
    const std::string which = "link " + in_quotes(name != nullptr ? name : "") + " (line " +
                              std::to_string(mass->Row()) + ")";
    std::istringstream in{std::string(value)};
    in.imbue(std::locale::classic());
    double kg = 0.0;
    in >> kg;
    if (in.fail() || !in.eof() || !std::isfinite(kg)) {
      fail_model(source, which + " has <mass value=\"" + std::string(value) +
                             "\">, which is not a finite number (urdfdom would take it as 0 kg)");
    }
    if (kg < 0.0) fail_model(source, which + " has a negative <mass> (" + format_double(kg) + " kg)");
  }
}

// urdfdom accepts links that hang off a joint cycle (root -> x, and b -> c -> b, or a joint
// whose parent is its child: every link but the root has a parent), and a link that is the
// child of two joints; the walks of the Loader would then not end (or take exponential
// time). A URDF is a tree: every link is reached from the root exactly once.
void check_tree(const ::urdf::ModelInterface& model, const std::string& source) {
  const LinkPtr root = model.getRoot();
  if (!root) return;  // the Loader says so
  std::map<std::string, std::string> reached_by;  // link -> the joint it was reached through
  reached_by[root->name] = "";
  std::vector<LinkPtr> pending = {root};
  while (!pending.empty()) {
    const LinkPtr link = pending.back();
    pending.pop_back();
    for (const auto& joint : link->child_joints) {
      const auto child = model.links_.find(joint->child_link_name);
      if (child == model.links_.end()) continue;
      const auto [at, first] = reached_by.emplace(child->first, joint->name);
      if (!first) {
        fail_read(source, "not a valid URDF: link " + in_quotes(child->first) + " is the child of two joints, " +
                              in_quotes(at->second) + " and " + in_quotes(joint->name) + " (a URDF is a tree)");
      }
      pending.push_back(child->second);
    }
  }
  std::vector<std::string> unreached;
  for (const auto& [name, link] : model.links_) {
    if (reached_by.count(name) != 0) continue;
    if (unreached.size() == 12) {
      unreached.push_back("... " + std::to_string(model.links_.size() - reached_by.size()) + " in all");
      break;
    }
    unreached.push_back(name);
  }
  if (!unreached.empty()) {
    fail_read(source, std::string("not a valid URDF: ") + (unreached.size() == 1 ? "link " : "links ") +
                          join(unreached) + (unreached.size() == 1 ? " is" : " are") +
                          " not connected to the root link " + in_quotes(root->name) +
                          " (a joint cycle, or a joint whose parent is its child)");
  }
}

// URDF requires a <limit> on revolute and prismatic joints and urdfdom refuses a file
// without one, but published files (Drake's benchmark iiwa) omit it. Parse the text with
// urdfdom's own XML library first, give such joints a placeholder <limit effort="0"
// velocity="0"/> and remember their names, so their limits are read as absent.
Parsed parse(const std::string& xml, const std::string& source) {
  // TinyXML skips a DOCTYPE and does not expand entities; urdfdom then reports a missing
  // <robot>. Say what is wrong instead.
  for (const char* declaration : {"<!DOCTYPE", "<!ENTITY"}) {
    if (const std::size_t at = xml.find(declaration); at != std::string::npos) {
      const auto line = 1 + std::count(xml.begin(), xml.begin() + static_cast<std::ptrdiff_t>(at), '\n');
      fail_read(source, std::string("has a ") + (declaration[2] == 'D' ? "DOCTYPE" : "entity declaration") +
                            " (line " + std::to_string(line) +
                            "); DOCTYPE and entity declarations are not supported in URDF files");
    }
  }
  TiXmlDocument document;
  document.Parse(xml.c_str());
  if (document.Error()) {
    std::string what = "XML does not parse: ";
    what += document.ErrorDesc();
    if (document.ErrorRow() > 0) {
      what += " (line " + std::to_string(document.ErrorRow()) + ", column " +
              std::to_string(document.ErrorCol()) + ")";
    }
    fail_read(source, what);
  }
  refuse_percent_signs(document, source);
  Parsed parsed;
  std::string text = xml;
  if (TiXmlElement* robot = document.RootElement(); robot != nullptr && robot->ValueStr() == "robot") {
    check_masses(*robot, source);
    for (TiXmlElement* joint = robot->FirstChildElement("joint"); joint != nullptr;
         joint = joint->NextSiblingElement("joint")) {
      const char* type = joint->Attribute("type");
      const char* name = joint->Attribute("name");
      if (type == nullptr || name == nullptr || joint->FirstChildElement("limit") != nullptr) continue;
      if (std::string(type) == "revolute" || std::string(type) == "prismatic") {
        TiXmlElement limit("limit");
        limit.SetAttribute("effort", "0");
        limit.SetAttribute("velocity", "0");
        joint->InsertEndChild(limit);
        parsed.joints_without_limit.insert(name);
      }
    }
    if (!parsed.joints_without_limit.empty()) {
      TiXmlPrinter printer;
      document.Accept(&printer);
      text = printer.Str();
    }
  }

  // console_bridge's output handler is process-wide: swap it under a lock.
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  CaptureOutput capture;
  console_bridge::useOutputHandler(&capture);
  std::string exception_text;
  try {
    parsed.model = ::urdf::parseURDF(text);
  } catch (const std::exception& e) {
    exception_text = e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  if (!parsed.model) {
    std::vector<std::string> reasons = capture.errors;
    if (!exception_text.empty()) reasons.push_back(exception_text);
    if (reasons.size() > 2) reasons.resize(2);  // the first ones say what; the rest is the unwinding
    std::string what = "not a valid URDF";
    if (!reasons.empty()) what += ": " + join(reasons, "; ");
    for (char& c : what) {
      if (c == '\n' || c == '\r') c = ' ';
    }
    fail_read(source, what);
  }
  check_tree(*parsed.model, source);
  for (const std::string& warning : capture.warnings) parsed.parser_warnings.push_back("urdfdom: " + warning);
  return parsed;
}

// ---- geometry -------------------------------------------------------------------------------

Transform to_transform(const ::urdf::Pose& pose) {
  const Eigen::Quaterniond rotation(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  Transform t = Transform::Identity();
  t.linear() = rotation.normalized().toRotationMatrix();
  t.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return t;
}

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(),  //
      v.z(), 0.0, -v.x(),   //
      -v.y(), v.x(), 0.0;
  return m;
}

// A rotation taking the z axis onto the unit vector `axis` (exact for coordinate axes):
// R = I + [v]x + [v]x^2 / (1 + c), v = z x axis, c = z . axis; near -z, flip about x first.
Eigen::Matrix3d align_z_to(const Eigen::Vector3d& axis) {
  if (axis.z() < -0.5) {
    const Eigen::Matrix3d flip = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();  // Rx(pi)
    return flip * align_z_to(flip * axis);
  }
  const Eigen::Vector3d v = Eigen::Vector3d::UnitZ().cross(axis);
  const Eigen::Matrix3d k = skew(v);
  return Eigen::Matrix3d::Identity() + k + k * k / (1.0 + axis.z());
}

bool is_fixed(const ::urdf::Joint& joint) { return joint.type == ::urdf::Joint::FIXED; }

const char* type_name(int type) {
  switch (type) {
    case ::urdf::Joint::REVOLUTE: return "revolute";
    case ::urdf::Joint::CONTINUOUS: return "continuous";
    case ::urdf::Joint::PRISMATIC: return "prismatic";
    case ::urdf::Joint::FLOATING: return "floating";
    case ::urdf::Joint::PLANAR: return "planar";
    case ::urdf::Joint::FIXED: return "fixed";
    default: return "unknown";
  }
}

// ---- the tree and the chain -----------------------------------------------------------------

struct MassPart {
  double mass;
  Eigen::Vector3d com;      // in the body's link frame
  Eigen::Matrix3d inertia;  // about com, in the body's link frame
};

// Mass-weighted centre of mass and the parallel-axis theorem.
Inertial merge(const std::vector<MassPart>& parts) {
  Inertial out;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (const MassPart& part : parts) {
    out.mass += part.mass;
    moment += part.mass * part.com;
  }
  if (out.mass > 0.0) out.com = moment / out.mass;
  for (const MassPart& part : parts) {
    const Eigen::Vector3d d = part.com - out.com;
    out.inertia += part.inertia +
                   part.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  return out;
}

std::string plural(const std::vector<std::string>& names, const std::string& one, const std::string& many) {
  return (names.size() == 1 ? "joint " + names[0] + " " + one : "joints " + join(names) + " " + many);
}

class Loader {
 public:
  Loader(Parsed parsed, std::string source) : parsed_(std::move(parsed)), model_(*parsed_.model),
                                              source_(std::move(source)) {
    warnings_ = parsed_.parser_warnings;
  }

  LoadReport run(const Options& options) {
    LinkPtr base = options.base_link.empty() ? model_.getRoot() : require(options.base_link, "base");
    if (!base) fail_model(source_, "the URDF has no root link");
    const std::string tip_name = options.tip_link.empty() ? default_tip(base) : options.tip_link;
    LinkPtr tip = require(tip_name, "tip");
    if (base == tip) {
      fail_model(source_, "base link and tip link are the same link " + in_quotes(base->name) +
                              ": there is no joint between them");
    }

    // The path: up from the base to the common ancestor (fixed joints only), then down.
    const std::vector<LinkPtr> up = to_root(base);
    const std::vector<LinkPtr> down = to_root(tip);
    std::set<const ::urdf::Link*> above_base;
    for (const LinkPtr& link : up) above_base.insert(link.get());
    LinkPtr common;
    for (const LinkPtr& link : down) {
      if (above_base.count(link.get()) != 0) {
        common = link;
        break;
      }
    }
    if (!common) fail_model(source_, "no path from base link " + in_quotes(base->name) + " to tip link " + in_quotes(tip->name));

    Transform pending = Transform::Identity();  // fixed transforms not yet given to a joint
    for (const LinkPtr& link : up) {
      if (link == common) break;
      const ::urdf::Joint& joint = *link->parent_joint;
      if (!is_fixed(joint)) {
        fail_model(source_, "no path from base link " + in_quotes(base->name) + " to tip link " +
                                in_quotes(tip->name) + ": " + in_quotes(base->name) + " is not above " +
                                in_quotes(tip->name) + " in the tree, and between it and their common ancestor " +
                                in_quotes(common->name) + " lies the " + type_name(joint.type) + " joint " +
                                in_quotes(joint.name) + " (only fixed joints may lie there)");
      }
      pending = pending * to_transform(joint.parent_to_joint_origin_transform).inverse();
    }
    std::vector<JointPtr> path;
    for (const LinkPtr& link : down) {
      if (link == common) break;
      path.push_back(link->parent_joint);
    }
    std::reverse(path.begin(), path.end());

    std::vector<JointPtr> moving;
    for (const JointPtr& joint : path) {
      if (is_fixed(*joint)) continue;
      const int type = joint->type;
      if (type != ::urdf::Joint::REVOLUTE && type != ::urdf::Joint::CONTINUOUS &&
          type != ::urdf::Joint::PRISMATIC) {
        fail_model(source_, "joint " + in_quotes(joint->name) + " on the path from " + in_quotes(base->name) +
                                " to " + in_quotes(tip->name) + " is a " + type_name(type) +
                                " joint; only revolute, continuous, prismatic and fixed joints are supported");
      }
      if (joint->mimic) {
        fail_model(source_, "joint " + in_quotes(joint->name) + " on the path from " + in_quotes(base->name) +
                                " to " + in_quotes(tip->name) + " is a <mimic> joint (it follows " +
                                in_quotes(joint->mimic->joint_name) + "); a chain joint must move on its own");
      }
      moving.push_back(joint);
    }
    if (moving.empty()) {
      fail_model(source_, "no moving joint between base link " + in_quotes(base->name) + " and tip link " +
                              in_quotes(tip->name) + ": only fixed joints");
    }
    if (static_cast<int>(moving.size()) > kMaxDof) {
      std::vector<std::string> names;
      for (const JointPtr& joint : moving) names.push_back(joint->name);
      fail_model(source_, "the path from " + in_quotes(base->name) + " to " + in_quotes(tip->name) + " has " +
                              std::to_string(moving.size()) + " moving joints (" + join(names) +
                              "); at most " + std::to_string(kMaxDof) + " are supported");
    }

    std::vector<Joint> joints;
    std::vector<std::string> no_limit, zero_effort;
    for (const JointPtr& urdf_joint : path) {
      const Transform origin = to_transform(urdf_joint->parent_to_joint_origin_transform);
      if (is_fixed(*urdf_joint)) {
        pending = pending * origin;
        continue;
      }
      joints.push_back(make_joint(*urdf_joint, pending * origin, no_limit, zero_effort));
      pending = Transform::Identity();
    }
    if (!no_limit.empty()) warnings_.push_back(plural(no_limit, "has no <limit>; no position or torque limits",
                                                      "have no <limit>; no position or torque limits"));
    if (!zero_effort.empty()) {
      warnings_.push_back(plural(zero_effort, "has effort=\"0\" (unspecified); no torque limit",
                                 "have effort=\"0\" (unspecified); no torque limits"));
    }
    add_inertials(moving, joints);

    const std::string name = model_.getName().empty() ? "robot" : model_.getName();
    try {
      Chain chain(name, std::move(joints), Transform::Identity(), pending,
                  "URDF " + source_ + ": " + base->name + " -> " + tip->name);
      for (std::string& warning : warnings_) warning = printable(warning);  // one line each
      return LoadReport{std::move(chain), warnings_, base->name, tip->name};
    } catch (const std::invalid_argument& e) {
      fail_model(source_, e.what());
    }
  }

 private:
  LinkPtr link(const std::string& name) const {
    const auto it = model_.links_.find(name);
    return it == model_.links_.end() ? nullptr : LinkPtr(it->second);
  }

  LinkPtr require(const std::string& name, const char* role) const {
    LinkPtr found = link(name);
    if (!found) fail_model(source_, std::string("unknown ") + role + " link " + in_quotes(name) + suggest_links(model_, name));
    return found;
  }

  LinkPtr child(const ::urdf::Joint& joint) const { return link(joint.child_link_name); }

  // parse() has checked that the links form a tree, so the walks below end; each is still
  // bounded by the number of links (a walk longer than that would be going round a cycle).
  void check_depth(std::size_t steps) const {
    if (steps > model_.links_.size()) fail_model(source_, "the links do not form a tree (a joint cycle)");
  }

  std::vector<LinkPtr> to_root(LinkPtr link) const {
    std::vector<LinkPtr> path;
    while (link) {
      check_depth(path.size());
      path.push_back(link);
      link = link->getParent();
    }
    return path;
  }

  void leaves(const LinkPtr& from, std::vector<std::string>& out, std::size_t depth = 0) const {
    check_depth(depth);
    if (from->child_joints.empty()) out.push_back(from->name);
    for (const auto& joint : from->child_joints) {
      if (LinkPtr next = child(*joint)) leaves(next, out, depth + 1);
    }
  }

  // Non-fixed joints reachable from `from` through fixed joints only; `rigid` gets the
  // links passed on the way (`from` included).
  void next_moving(const LinkPtr& from, std::vector<JointPtr>& out, std::vector<std::string>& rigid,
                   std::size_t depth = 0) const {
    check_depth(depth);
    rigid.push_back(from->name);
    for (const auto& joint : from->child_joints) {
      if (!is_fixed(*joint)) {
        out.push_back(joint);
      } else if (LinkPtr next = child(*joint)) {
        next_moving(next, out, rigid, depth + 1);
      }
    }
  }

  std::string default_tip(const LinkPtr& base) {
    LinkPtr current = base;  // the top of the base link's rigid body
    for (std::size_t steps = 0; current->parent_joint && is_fixed(*current->parent_joint) && current->getParent();
         ++steps) {
      check_depth(steps);
      current = current->getParent();
    }
    bool any = false;
    for (std::size_t steps = 0;; ++steps) {
      check_depth(steps);
      std::vector<JointPtr> next;
      std::vector<std::string> rigid;
      next_moving(current, next, rigid);
      if (next.empty()) break;
      if (next.size() > 1) {
        std::vector<std::string> names, candidates;
        for (const JointPtr& joint : next) names.push_back(joint->name);
        leaves(current, candidates);
        fail_model(source_, "the default tip link is ambiguous: after link " + in_quotes(current->name) +
                                " the moving joints branch (" + join(names) + "); candidate tip links: " +
                                join(candidates) + "; pass one of them as the tip, or a link before the branch (" +
                                join(rigid) + ")");
      }
      any = true;
      current = child(*next.front());
      if (!current) fail_model(source_, "joint " + in_quotes(next.front()->name) + " has no child link");
    }
    if (!any) {
      fail_model(source_, "no moving joint below base link " + in_quotes(base->name) + ": nothing to load as a chain");
    }
    // The fixed frames after the last moving joint: take their leaf if they are one path.
    LinkPtr end = current;
    for (std::size_t steps = 0; end->child_joints.size() == 1; ++steps) {
      check_depth(steps);
      LinkPtr next = child(*end->child_joints.front());
      if (!next) break;
      end = next;
    }
    if (end->child_joints.empty()) return end->name;
    std::vector<std::string> frames;
    leaves(current, frames);
    warnings_.push_back("default tip: " + in_quotes(current->name) + " (the last moving joint's link); the fixed frames "
                        "after it branch (" + join(frames) + "): pass one as the tip to use it");
    return current->name;
  }

  Joint make_joint(const ::urdf::Joint& in, const Transform& before_axis, std::vector<std::string>& no_limit,
                   std::vector<std::string>& zero_effort) const {
    const Eigen::Vector3d axis(in.axis.x, in.axis.y, in.axis.z);
    // Only the direction counts. norm() squares the components (1e-200 underflows to 0,
    // 1e200 overflows), so scale by the largest one first, as stableNorm() does: any finite
    // axis that is not exactly zero has a direction.
    const double largest = axis.allFinite() ? axis.cwiseAbs().maxCoeff() : 0.0;
    if (!(largest > 0.0)) {
      fail_model(source_, "joint " + in_quotes(in.name) + " has a zero or invalid <axis> (" + format_double(axis.x()) +
                              " " + format_double(axis.y()) + " " + format_double(axis.z()) + ")");
    }
    const Eigen::Vector3d scaled = axis / largest;  // largest component +-1, norm in [1, sqrt 3]
    const Eigen::Matrix3d align = align_z_to(scaled / scaled.norm());
    Joint joint;
    joint.name = in.name;
    joint.type = in.type == ::urdf::Joint::PRISMATIC ? JointType::Prismatic : JointType::Revolute;
    Transform r = Transform::Identity();
    r.linear() = align;
    joint.before = before_axis * r;
    joint.after = r.inverse();

    if (parsed_.joints_without_limit.count(in.name) != 0) {
      no_limit.push_back(in.name);
    } else if (in.limits) {
      const ::urdf::JointLimits& limits = *in.limits;
      if (std::isnan(limits.effort) || limits.effort < 0.0) {
        fail_model(source_, "joint " + in_quotes(in.name) + " has an invalid effort limit (" +
                                format_double(limits.effort) + ")");
      }
      if (limits.effort == 0.0) {
        zero_effort.push_back(in.name);
      } else {
        joint.torque_min = -limits.effort;
        joint.torque_max = limits.effort;
      }
      if (in.type != ::urdf::Joint::CONTINUOUS) {
        if (std::isnan(limits.lower) || std::isnan(limits.upper) || limits.lower > limits.upper) {
          fail_model(source_, "joint " + in_quotes(in.name) + " has lower limit " + format_double(limits.lower) +
                                  " above upper limit " + format_double(limits.upper));
        }
        joint.q_min = limits.lower;
        joint.q_max = limits.upper;
      }
    }
    return joint;
  }

  // Each moving joint's body: its child link and the links fixed to it (not the next chain
  // joint's side). Links beyond other moving joints are left out and reported.
  void collect_body(const LinkPtr& from, const Transform& to_body, const JointPtr& next_chain_joint,
                    std::vector<MassPart>& parts, bool& has_data,
                    std::vector<std::pair<std::string, double>>& left_out, std::size_t depth = 0) const {
    check_depth(depth);
    if (from->inertial) {
      has_data = true;
      const ::urdf::Inertial& in = *from->inertial;
      const Transform frame = to_body * to_transform(in.origin);  // inertial frame in the body frame
      Eigen::Matrix3d inertia;
      inertia << in.ixx, in.ixy, in.ixz,  //
          in.ixy, in.iyy, in.iyz,         //
          in.ixz, in.iyz, in.izz;
      const Eigen::Matrix3d r = frame.linear();
      parts.push_back({in.mass, frame.translation(), r * inertia * r.transpose()});
    }
    for (const auto& joint : from->child_joints) {
      LinkPtr next = child(*joint);
      if (!next || joint == next_chain_joint) continue;
      if (is_fixed(*joint)) {
        collect_body(next, to_body * to_transform(joint->parent_to_joint_origin_transform), next_chain_joint,
                     parts, has_data, left_out, depth + 1);
      } else {
        left_out.emplace_back(joint->name, subtree_mass(next));
      }
    }
  }

  double subtree_mass(const LinkPtr& from, std::size_t depth = 0) const {
    check_depth(depth);
    double mass = from->inertial ? from->inertial->mass : 0.0;
    for (const auto& joint : from->child_joints) {
      if (LinkPtr next = child(*joint)) mass += subtree_mass(next, depth + 1);
    }
    return mass;
  }

  void add_inertials(const std::vector<JointPtr>& moving, std::vector<Joint>& joints) {
    std::vector<Inertial> inertials;
    std::vector<std::string> missing;
    std::vector<std::pair<std::string, double>> left_out;
    for (std::size_t i = 0; i < moving.size(); ++i) {
      const JointPtr next_chain_joint = i + 1 < moving.size() ? moving[i + 1] : nullptr;
      std::vector<MassPart> parts;
      bool has_data = false;
      LinkPtr body = child(*moving[i]);
      collect_body(body, Transform::Identity(), next_chain_joint, parts, has_data, left_out);
      if (!has_data) missing.push_back(body->name);
      inertials.push_back(merge(parts));
    }
    if (!missing.empty()) {
      warnings_.push_back(std::string(missing.size() == 1 ? "link " : "links ") + join(missing) + " (and the links "
                          "fixed to " + (missing.size() == 1 ? "it" : "them") + ") " +
                          (missing.size() == 1 ? "has" : "have") + " no <inertial>: the chain has no inertials "
                          "(no gravity torque)");
      return;
    }
    for (std::size_t i = 0; i < joints.size(); ++i) joints[i].inertial = inertials[i];
    std::vector<std::string> dropped;
    for (const auto& [name, mass] : left_out) {
      if (mass > 0.0) dropped.push_back(name + " (" + format_double(mass) + " kg)");
    }
    if (!dropped.empty()) {
      warnings_.push_back("the inertials leave out the mass beyond moving joints that are not in the chain: " +
                          join(dropped));
    }
  }

  Parsed parsed_;
  const ::urdf::ModelInterface& model_;
  std::string source_;
  std::vector<std::string> warnings_;
};

}  // namespace

LoadReport load_string(const std::string& xml, const Options& options, const std::string& source_name) {
  Loader loader(parse(xml, source_name), source_name);
  return loader.run(options);
}

LoadReport load_file(const std::string& path, const Options& options) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (!std::filesystem::exists(status)) fail_read(path, "no such file");
  if (std::filesystem::is_directory(status)) fail_read(path, "is a directory, not a URDF file");
  std::string text;
  try {
    text = read_input_file(path);
  } catch (const std::exception& e) {  // InputError, or a bad FTFORCE_MAX_INPUT_BYTES
    fail_read(path, e.what());
  }
  return load_string(text, options, path);
}

LoadReport load_named(const std::string& name, const Options& options, const std::string& base_dir,
                      bundled::LocatedUrdf* located) {
  const bundled::LocatedUrdf found = bundled::locate_urdf(name, base_dir);
  Options chosen = options;
  if (found.entry != nullptr) {
    if (chosen.base_link.empty()) chosen.base_link = found.entry->base_link;
    if (chosen.tip_link.empty()) chosen.tip_link = found.entry->tip_link;
  }
  if (located != nullptr) *located = found;
  return load_file(found.path, chosen);
}

}  // namespace ftforce::urdf
