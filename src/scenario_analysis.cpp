// scenario_analysis.cpp — the sections that say what to run and how: `faults` (the fault
// sets), `strategies`, and the top-level policies `prefer`, `tie_tolerance`, `gravity` and
// `on_unreachable`.
// Room: scenario reader. May touch fault, solver options.
#include "scenario_sections.hpp"

#include "suggest.hpp"
#include "text.hpp"

#include <algorithm>
#include <cmath>

namespace ftforce::sections {
namespace {

using detail::in_quotes;

}  // namespace

std::vector<std::string> strategy_words() {
  std::vector<std::string> out;
  for (Strategy s : {Strategy::RobotFirst, Strategy::HumanFirst, Strategy::Optimal}) out.emplace_back(to_string(s));
  return out;
}

Faults read_faults(Reader& r, const Item& item, const Chain& chain, const ForceTask& task) {
  Faults out;
  const std::vector<int>& task_joints = task.joints;
  if (yaml::is_word(item, "all")) {
    out.all_single = true;
    for (int j : task_joints) out.sets.push_back(FaultSet{j});
    return out;
  }
  if (item.node.IsMap()) {
    // {up_to: K}: every set of 1..K locked task joints, by size, then lexicographic.
    r.check_keys(item, {"up_to"});
    const std::optional<Item> up_to = r.find(item, "up_to");
    if (!up_to) r.fail(item, "expected {up_to: K}, K the largest number of joints locked together");
    const int nt = static_cast<int>(task_joints.size());
    const double k = r.number(*up_to);
    if (k != std::floor(k)) r.fail(*up_to, "up_to must be a whole number, got " + echo_number(k));
    if (k < 1 || k > nt) {
      r.fail(*up_to, "up_to " + echo_number(k) + " is out of range 1.." + std::to_string(nt) + " (the task has " +
                         std::to_string(nt) + " joint" + (nt == 1 ? "" : "s") + ")");
    }
    out.up_to = static_cast<int>(k);
    out.sets = fault_sets_up_to(task_joints, out.up_to);
    return out;
  }
  if (!item.node.IsSequence()) {
    r.fail(item, "expected a list of fault sets such as [[2], [1, 3]], {up_to: K}, or the word all; got " +
                     yaml::describe(item.node));
  }
  const std::vector<Item> entries = r.list(item, "a list of fault sets");
  if (entries.empty()) r.fail(item, "the list is empty: give at least one fault set, such as [2], or the word all");
  for (std::size_t e = 0; e < entries.size(); ++e) {
    const Item& entry = entries[e];
    if (!entry.node.IsSequence()) {
      r.fail(entry, "expected a list of the joints locked together, such as [2] (write [[2], [3]] for two faults, "
                    "[[2, 3]] for one fault of two joints); got " + yaml::describe(entry.node));
    }
    const std::vector<Item> joints = r.list(entry, "");
    if (joints.empty()) r.fail(entry, "the fault set is empty: name at least one locked joint");
    FaultSet set;
    for (const Item& element : joints) {
      const int j = joint_ref(r, element, chain);
      if (set.contains(j)) r.fail(element, "joint " + std::to_string(j + 1) + " is named twice");
      if (std::find(task_joints.begin(), task_joints.end(), j) == task_joints.end()) {
        r.fail(element, "joint " + std::to_string(j + 1) + " is not one of task.joints " + joints_text(task_joints) +
                            "; only joints that produce the force can lock in this model");
      }
      set.add(j);
    }
    for (std::size_t k = 0; k < e; ++k) {
      if (out.sets[k] == set) {
        r.fail(entry, "locks the same joints " + set.to_string() + " as faults[" + std::to_string(k) + "]");
      }
    }
    out.sets.push_back(set);
  }
  return out;
}

std::vector<Strategy> read_strategies(const Reader& r, const std::optional<Item>& item) {
  if (!item) return {Strategy::RobotFirst, Strategy::HumanFirst, Strategy::Optimal};
  std::vector<Strategy> out;
  const std::vector<std::string> words = strategy_words();
  const std::vector<Item> items = r.list(*item, "a list of strategies (" + detail::join(words) + ")");
  if (items.empty()) r.fail(*item, "the list is empty: name at least one of " + detail::join(words));
  for (const Item& element : items) {
    const std::string name = r.word(element, "strategy", words);
    const Strategy strategy = *strategy_from_string(name.c_str());
    if (std::find(out.begin(), out.end(), strategy) != out.end()) {
      r.fail(element, "strategy " + in_quotes(name) + " is named twice");
    }
    out.push_back(strategy);
  }
  return out;
}

void read_policies(Reader& r, const Item& root, const Chain& chain, Scenario& s) {
  if (std::optional<Item> prefer = r.find(root, "prefer")) {
    s.options.prefer = r.word(*prefer, "prefer value", {"robot", "human"}) == "robot" ? Prefer::Robot : Prefer::Human;
    if (std::find(s.strategies.begin(), s.strategies.end(), Strategy::Optimal) == s.strategies.end()) {
      s.warnings.push_back("prefer: has no effect: it only steers the optimal strategy, which strategies does not list");
    }
  }
  if (std::optional<Item> tie = r.find(root, "tie_tolerance")) {
    s.options.tie_tolerance = r.number(*tie);
    if (!(s.options.tie_tolerance >= 0.0)) {
      r.fail(*tie, "must be >= 0 (0: exact ties only), got " + echo_number(s.options.tie_tolerance));
    }
  }
  if (std::optional<Item> gravity = r.find(root, "gravity")) {
    s.options.gravity = r.boolean(*gravity);
    if (s.options.gravity && !chain.has_inertials()) {
      r.fail(*gravity, "true needs the link masses, and robot " + in_quotes(chain.name()) +
                           " has none (give every inline joint a mass, or write gravity: false)");
    }
  } else {
    s.options.gravity = chain.has_inertials();
  }
  if (std::optional<Item> unreachable = r.find(root, "on_unreachable")) {
    s.unreachable_is_error = r.word(*unreachable, "on_unreachable value", {"warn", "error"}) == "error";
  }
}

}  // namespace ftforce::sections
