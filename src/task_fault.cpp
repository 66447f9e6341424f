// task_fault.cpp — validation of force tasks and enumeration of fault sets.
#include "ftforce/fault.hpp"
#include "ftforce/task.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ftforce {

const char* to_string(Component component) noexcept {
  switch (component) {
    case Component::Fx: return "fx";
    case Component::Fy: return "fy";
    case Component::Fz: return "fz";
    case Component::Mx: return "mx";
    case Component::My: return "my";
    case Component::Mz: return "mz";
  }
  return "?";
}

std::optional<Component> component_from_string(const std::string& name) noexcept {
  static constexpr Component all[] = {Component::Fx, Component::Fy, Component::Fz,
                                      Component::Mx, Component::My, Component::Mz};
  for (Component c : all) {
    if (name == to_string(c)) return c;
  }
  return std::nullopt;
}

ForceTask resolve_task(const Chain& chain, const ForceTask& task) {
  ForceTask out = task;
  if (out.components.empty()) throw std::invalid_argument("task components: the list is empty");
  for (std::size_t i = 1; i < out.components.size(); ++i) {
    if (static_cast<int>(out.components[i]) <= static_cast<int>(out.components[i - 1])) {
      throw std::invalid_argument(
          "task components: must be distinct and in the order fx fy fz mx my mz ('" +
          std::string(to_string(out.components[i])) + "' comes too late)");
    }
  }
  if (out.joints.empty()) {
    for (int j = 0; j < chain.dof(); ++j) out.joints.push_back(j);
  }
  for (std::size_t i = 0; i < out.joints.size(); ++i) {
    const int j = out.joints[i];
    if (j < 0 || j >= chain.dof()) {
      throw std::invalid_argument("task joints: joint " + std::to_string(j + 1) + " is out of range 1.." +
                                  std::to_string(chain.dof()));
    }
    if (i > 0 && j <= out.joints[i - 1]) {
      throw std::invalid_argument("task joints: must be distinct and increasing (joint " +
                                  std::to_string(j + 1) + ")");
    }
  }
  if (!(out.rank_tolerance > 0.0 && out.rank_tolerance < 1.0)) {
    throw std::invalid_argument("task rank_tolerance: must be in (0, 1)");
  }
  if (!out.weights.empty()) {
    if (out.weights.size() != out.components.size()) {
      throw std::invalid_argument("task weights: needs one weight per task component (" +
                                  std::to_string(out.components.size()) + "), got " +
                                  std::to_string(out.weights.size()));
    }
    for (std::size_t i = 0; i < out.weights.size(); ++i) {
      if (!(std::isfinite(out.weights[i]) && out.weights[i] > 0.0)) {
        throw std::invalid_argument("task weights: weight " + std::to_string(i + 1) + " (" +
                                    to_string(out.components[i]) + ") must be positive and finite");
      }
    }
  }
  return out;
}

std::vector<int> FaultSet::joints() const {
  std::vector<int> list;
  for (int j = 0; j < kMaxDof; ++j) {
    if (contains(j)) list.push_back(j);
  }
  return list;
}

std::string FaultSet::to_string() const {
  std::string text = "{";
  for (int j : joints()) text += (text.size() > 1 ? ", " : "") + std::to_string(j + 1);
  return text + "}";
}

std::vector<FaultSet> fault_sets(const std::vector<int>& joints, int size) {
  std::vector<FaultSet> sets;
  const int n = static_cast<int>(joints.size());
  if (size < 0 || size > n) return sets;
  // Walk the combinations of positions 0..n-1 in lexicographic order.
  std::vector<int> pick(static_cast<std::size_t>(size));
  for (int i = 0; i < size; ++i) pick[static_cast<std::size_t>(i)] = i;
  while (true) {
    FaultSet set;
    for (int p : pick) set.add(joints[static_cast<std::size_t>(p)]);
    sets.push_back(set);
    int i = size - 1;
    while (i >= 0 && pick[static_cast<std::size_t>(i)] == n - size + i) --i;
    if (i < 0) break;
    ++pick[static_cast<std::size_t>(i)];
    for (int k = i + 1; k < size; ++k) pick[static_cast<std::size_t>(k)] = pick[static_cast<std::size_t>(k - 1)] + 1;
  }
  return sets;
}

std::vector<FaultSet> all_fault_sets(const std::vector<int>& joints) {
  std::vector<FaultSet> sets;
  for (int size = 1; size <= static_cast<int>(joints.size()); ++size) {
    std::vector<FaultSet> part = fault_sets(joints, size);
    sets.insert(sets.end(), part.begin(), part.end());
  }
  return sets;
}

std::vector<FaultSet> fault_sets_up_to(const std::vector<int>& task_joints, int k) {
  const int nt = static_cast<int>(task_joints.size());
  if (k < 1 || k > nt) {
    throw std::invalid_argument("up_to " + std::to_string(k) + " is out of range 1.." + std::to_string(nt) +
                                " (the task has " + std::to_string(nt) + " joint" + (nt == 1 ? "" : "s") + ")");
  }
  std::vector<FaultSet> out;
  for (int size = 1; size <= k; ++size) {
    const std::vector<FaultSet> part = fault_sets(task_joints, size);
    out.insert(out.end(), part.begin(), part.end());
  }
  return out;
}

}  // namespace ftforce
