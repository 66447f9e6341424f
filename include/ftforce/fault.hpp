// ftforce/fault.hpp — which joints are locked. Room: fault layer; a value type and the
// enumeration of every possible fault set, nothing else.
#pragma once

#include "ftforce/chain.hpp"

#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

namespace ftforce {

/// A set of locked joints, as a bit mask over 0-based chain joint indices. Cheap to copy.
class FaultSet {
 public:
  constexpr FaultSet() noexcept = default;
  /// FaultSet{1} locks chain joint index 1 (the paper's "joint 2"). Indices must be in
  /// [0, kMaxDof); out-of-range ones make the set invalid (see valid()).
  constexpr FaultSet(std::initializer_list<int> joints) noexcept {
    for (int j : joints) add(j);
  }
  static constexpr FaultSet from_mask(std::uint32_t mask) noexcept {
    FaultSet set;
    set.mask_ = mask;
    return set;
  }
  constexpr void add(int joint) noexcept {
    if (joint < 0 || joint >= kMaxDof) {
      invalid_ = true;
    } else {
      mask_ |= (1u << joint);
    }
  }
  [[nodiscard]] constexpr bool contains(int joint) const noexcept {
    return joint >= 0 && joint < kMaxDof && ((mask_ >> joint) & 1u) != 0;
  }
  [[nodiscard]] constexpr std::uint32_t mask() const noexcept { return mask_; }
  [[nodiscard]] constexpr int size() const noexcept { return __builtin_popcount(mask_); }
  [[nodiscard]] constexpr bool empty() const noexcept { return mask_ == 0; }
  /// False when an index outside [0, kMaxDof) was added.
  [[nodiscard]] constexpr bool valid() const noexcept { return !invalid_; }
  /// The locked joints, 0-based, increasing.
  [[nodiscard]] std::vector<int> joints() const;
  /// "{2, 3}" in 1-based joint numbers, as users and the paper number joints.
  [[nodiscard]] std::string to_string() const;
  friend constexpr bool operator==(const FaultSet&, const FaultSet&) = default;

 private:
  std::uint32_t mask_ = 0;
  bool invalid_ = false;
};

/// Every set of `size` joints drawn from `joints` (0-based), C(n, size) of them, in
/// lexicographic order of the 1-based numbers.
std::vector<FaultSet> fault_sets(const std::vector<int>& joints, int size);
/// Every non-empty proper and full subset: sizes 1..n, size by size.
std::vector<FaultSet> all_fault_sets(const std::vector<int>& joints);
/// Every set of 1..k locked joints of `task_joints` (0-based), by size, then lexicographic
/// (a scenario's `faults: {up_to: K}`, `ftforce faults --up-to K`). Throws
/// std::invalid_argument when k < 1 or k > task_joints.size().
[[nodiscard]] std::vector<FaultSet> fault_sets_up_to(const std::vector<int>& task_joints, int k);

}  // namespace ftforce
