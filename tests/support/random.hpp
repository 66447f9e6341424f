// tests/support/random.hpp — seeded random inputs for property tests.
//
// Every property test draws its inputs from here, so a failure is reproducible from two
// environment variables:
//   FTFORCE_SEED   base seed (unsigned 64-bit, decimal or 0x-hex; default kDefaultSeed)
//   FTFORCE_CASES  number of random cases per property (positive integer; default is the
//                  caller's, e.g. 1000). Long runs: FTFORCE_CASES=1000000.
// A malformed value throws std::invalid_argument (the test then fails; nothing is guessed).
//
// Each test takes its own stream, `make_rng("TestName")`: the base seed mixed with a hash of
// the stream name, so adding or reordering tests never changes another test's inputs.
// Put `SCOPED_TRACE(ftforce::test::describe_seed())` in a test to print the seed on failure.
//
// The generators use std::uniform_real_distribution and std::normal_distribution, whose
// outputs are implementation-defined: a seed reproduces the same cases with the same
// standard library (libstdc++ here), not across libraries.
//
// Header-only, no GoogleTest dependency.
#pragma once

#include "ftforce/chain.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace ftforce::test {

inline constexpr std::uint64_t kDefaultSeed = 20240607;
inline constexpr int kDefaultCases = 1000;

using Rng = std::mt19937_64;

namespace detail {
// Strict unsigned parse of an environment variable; `fallback` when unset or empty.
inline std::uint64_t env_unsigned(const char* variable, std::uint64_t fallback) {
  const char* text = std::getenv(variable);
  if (text == nullptr || *text == '\0') return fallback;
  errno = 0;
  char* end = nullptr;
  const unsigned long long value = std::strtoull(text, &end, 0);
  if (errno != 0 || end == text || *end != '\0' || text[0] == '-') {
    throw std::invalid_argument(std::string(variable) + "='" + text +
                                "' is not an unsigned integer");
  }
  return static_cast<std::uint64_t>(value);
}

// FNV-1a, 64 bit: a portable, stable hash for stream names (std::hash is neither).
inline std::uint64_t fnv1a(std::string_view text) noexcept {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (const char c : text) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

inline double uniform(Rng& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

inline bool chance(Rng& rng, double probability) { return uniform(rng, 0.0, 1.0) < probability; }
}  // namespace detail

/// Base seed: FTFORCE_SEED, or kDefaultSeed.
inline std::uint64_t seed() { return detail::env_unsigned("FTFORCE_SEED", kDefaultSeed); }

/// FTFORCE_CASES_SCALE (a positive number, default 1): multiplies every default case count,
/// so the sanitizer build runs the same properties on fewer cases (make test-sanitize).
inline double cases_scale() {
  const char* text = std::getenv("FTFORCE_CASES_SCALE");
  if (text == nullptr || *text == '\0') return 1.0;
  char* end = nullptr;
  const double value = std::strtod(text, &end);
  if (end == text || *end != '\0' || !(value > 0.0) || !std::isfinite(value)) {
    throw std::invalid_argument(std::string("FTFORCE_CASES_SCALE='") + text + "' is not a positive number");
  }
  return value;
}

/// Number of random cases per property: FTFORCE_CASES, or `default_count` times
/// FTFORCE_CASES_SCALE (at least 1).
inline int cases(int default_count = kDefaultCases) {
  const double scaled = std::max(1.0, std::round(default_count * cases_scale()));
  const std::uint64_t n = detail::env_unsigned("FTFORCE_CASES", static_cast<std::uint64_t>(scaled));
  if (n == 0 || n > 1'000'000'000ULL) {
    throw std::invalid_argument("FTFORCE_CASES must be in [1, 1e9], got " + std::to_string(n));
  }
  return static_cast<int>(n);
}

/// "FTFORCE_SEED=... FTFORCE_CASES=..." for SCOPED_TRACE, so a failure says how to rerun it.
inline std::string describe_seed(int default_count = kDefaultCases) {
  return "FTFORCE_SEED=" + std::to_string(seed()) + " FTFORCE_CASES=" + std::to_string(cases(default_count));
}

/// An independent generator for one test: the base seed mixed with the stream name.
inline Rng make_rng(std::string_view stream) {
  const std::uint64_t s = seed();
  const std::uint64_t h = detail::fnv1a(stream);
  std::seed_seq sequence{static_cast<std::uint32_t>(s), static_cast<std::uint32_t>(s >> 32),
                         static_cast<std::uint32_t>(h), static_cast<std::uint32_t>(h >> 32)};
  return Rng(sequence);
}

/// The interval random_pose samples joint `joint` from: [q_min, q_max] where finite, else
/// [-pi, pi] (rad or m) clipped to the finite bound; a half-open limit beyond [-pi, pi]
/// gives a 2 pi wide interval starting (or ending) at the finite bound.
inline std::pair<double, double> sample_interval(const Joint& joint) {
  constexpr double pi = std::numbers::pi;
  const bool has_min = std::isfinite(joint.q_min);
  const bool has_max = std::isfinite(joint.q_max);
  double lo = has_min ? joint.q_min : -pi;
  double hi = has_max ? joint.q_max : pi;
  if (lo > hi) {  // only one bound is finite and it lies outside [-pi, pi]
    if (has_min) {
      hi = lo + 2 * pi;
    } else {
      lo = hi - 2 * pi;
    }
  }
  return {lo, hi};
}

/// A joint vector (chain.dof() values, rad or m) uniformly within each joint's
/// sample_interval.
inline Eigen::VectorXd random_pose(const Chain& chain, Rng& rng) {
  Eigen::VectorXd q(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    const auto [lo, hi] = sample_interval(chain.joint(i));
    q[i] = lo == hi ? lo : detail::uniform(rng, lo, hi);
  }
  return q;
}

/// A uniformly random rotation (normalised Gaussian quaternion) and a translation with
/// each coordinate uniform in [-max_translation, max_translation] m.
inline Transform random_transform(Rng& rng, double max_translation = 0.5) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Quaterniond rotation;
  do {
    rotation.coeffs() << normal(rng), normal(rng), normal(rng), normal(rng);
  } while (rotation.norm() < 1e-6);
  rotation.normalize();
  Transform t = Transform::Identity();
  t.linear() = rotation.toRotationMatrix();
  for (int k = 0; k < 3; ++k) t.translation()[k] = detail::uniform(rng, -max_translation, max_translation);
  return t;
}

/// What random_dh_chain draws.
struct DhChainOptions {
  int min_joints = 2;                   ///< 1..kMaxDof
  int max_joints = 7;                   ///< min_joints..kMaxDof
  double prismatic_probability = 0.3;   ///< per joint
  double max_length = 0.5;              ///< m; |a|, |d| and the prismatic limits are within it
  bool offsets = true;                  ///< draw nonzero joint offsets (half of the joints)
  bool random_base = true;              ///< a random rigid base transform, else identity
  bool random_tool = true;              ///< a random rigid tool transform, else identity
};

/// A random DH chain and the table it was built from, so tests can rebuild it
/// independently (explicit DH products, KDL).
struct DhChainSample {
  DhConvention convention;
  std::vector<DhRow> rows;   ///< fields as DhRow documents for `convention`
  Transform base;
  Transform tool;
  /// Built by dh::standard / dh::modified from rows, base and tool; prismatic joints then
  /// get the position limits [-max_length, max_length] m (revolute joints stay unlimited),
  /// so random_pose draws revolute values in [-pi, pi] rad and prismatic ones within
  /// +-max_length.
  Chain chain;
};

namespace detail {
// An angle that is often one of the special values real tables use (0, +-pi/2, pi), so the
// aligned/degenerate geometries are exercised as well as generic ones.
inline double dh_angle(Rng& rng) {
  constexpr double pi = std::numbers::pi;
  if (chance(rng, 0.5)) {
    static constexpr double special[] = {0.0, pi / 2, -pi / 2, pi};
    return special[std::uniform_int_distribution<int>(0, 3)(rng)];
  }
  return uniform(rng, -pi, pi);
}

inline double dh_length(Rng& rng, double max_length) {
  return chance(rng, 0.3) ? 0.0 : uniform(rng, -max_length, max_length);
}
}  // namespace detail

/// A random chain of `convention` DH rows (revolute and prismatic joints, with offsets).
inline DhChainSample random_dh_chain(Rng& rng, DhConvention convention, const DhChainOptions& options = {}) {
  if (options.min_joints < 1 || options.max_joints > kMaxDof || options.min_joints > options.max_joints) {
    throw std::invalid_argument("DhChainOptions: need 1 <= min_joints <= max_joints <= kMaxDof");
  }
  constexpr double pi = std::numbers::pi;
  const int n = std::uniform_int_distribution<int>(options.min_joints, options.max_joints)(rng);
  std::vector<DhRow> rows(static_cast<std::size_t>(n));
  for (DhRow& row : rows) {
    row.type = detail::chance(rng, options.prismatic_probability) ? JointType::Prismatic : JointType::Revolute;
    row.a = detail::dh_length(rng, options.max_length);
    row.alpha = detail::dh_angle(rng);
    // The joint variable's own field (d for prismatic, theta for revolute) is ignored by the
    // model; it is still set to a value so that a model reading it by mistake shows up.
    row.d = detail::dh_length(rng, options.max_length);
    row.theta = row.type == JointType::Prismatic ? detail::dh_angle(rng) : detail::uniform(rng, -pi, pi);
    if (options.offsets && detail::chance(rng, 0.5)) {
      row.offset = row.type == JointType::Revolute ? detail::uniform(rng, -pi, pi)
                                                   : detail::uniform(rng, -options.max_length, options.max_length);
    }
  }
  const Transform base = options.random_base ? random_transform(rng, options.max_length) : Transform::Identity();
  const Transform tool = options.random_tool ? random_transform(rng, options.max_length) : Transform::Identity();
  const std::string name = std::string("random_") + to_string(convention);
  const Chain table = convention == DhConvention::Standard ? dh::standard(name, rows, base, tool)
                                                           : dh::modified(name, rows, base, tool);
  std::vector<Joint> joints = table.joints();
  for (Joint& joint : joints) {
    if (joint.type == JointType::Prismatic) {
      joint.q_min = -options.max_length;
      joint.q_max = options.max_length;
    }
  }
  return DhChainSample{convention, rows, base, tool, Chain(name, std::move(joints), base, tool)};
}

/// The number of prismatic joints in a table (for coverage checks).
inline int prismatic_count(const std::vector<DhRow>& rows) {
  int count = 0;
  for (const DhRow& row : rows) count += row.type == JointType::Prismatic ? 1 : 0;
  return count;
}

}  // namespace ftforce::test
