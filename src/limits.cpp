// limits.cpp — the grammar of limits (see ftforce/limits.hpp).
#include "ftforce/limits.hpp"

#include <limits>
#include <stdexcept>

namespace ftforce::limits {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string greater(double min, double max) {
  return "min " + echo_number(min) + " is greater than max " + echo_number(max);
}

std::string negative(double limit) { return "a symmetric limit must be >= 0, got " + echo_number(limit); }

// One side of {min, max}: a number (the same bound on every entry) or one per entry.
std::vector<double> side_numbers(Value& side, std::size_t n, const std::string& why, AllowedInfinity allowed,
                                 bool& lists) {
  if (side.shape() == Shape::Number) return std::vector<double>(n, side.number(allowed));
  lists = true;
  return side.numbers(n, why, allowed);
}

}  // namespace

Bounds read(Value& value, const Spec& spec) {
  Bounds out;
  const Shape shape = value.shape();
  const std::string min_hint = spec.side_unit + "; -.inf for none";
  const std::string max_hint = spec.side_unit + "; .inf for none";
  if (spec.single) {
    if (shape == Shape::Map) {
      value.check_sides();
      const double lo = value.side(false, min_hint)->number(AllowedInfinity::Negative);
      const double hi = value.side(true, max_hint)->number(AllowedInfinity::Positive);
      if (lo > hi) value.fail(greater(lo, hi));
      out.min = {lo};
      out.max = {hi};
      return out;
    }
    if (shape == Shape::List || shape == Shape::Other) value.fail_shape();
    // A number; the word none is not one here, and the front end says so.
    const double limit = value.number(AllowedInfinity::Positive);
    if (limit < 0) value.fail(negative(limit));
    out.min = {-limit};
    out.max = {limit};
    return out;
  }
  const std::size_t n = spec.size;
  switch (shape) {
    case Shape::NoneWord:
      out.none = true;
      out.min.assign(n, -kInf);
      out.max.assign(n, kInf);
      return out;
    case Shape::Map: {
      value.check_sides();
      bool lists = false;  // a label names the entry only where the user wrote entries
      out.min = side_numbers(*value.side(false, min_hint), n, spec.why, AllowedInfinity::Negative, lists);
      out.max = side_numbers(*value.side(true, max_hint), n, spec.why, AllowedInfinity::Positive, lists);
      for (std::size_t i = 0; i < n; ++i) {
        if (out.min[i] > out.max[i]) {
          value.fail((lists && i < spec.labels.size() ? spec.labels[i] + ": " : std::string()) +
                     greater(out.min[i], out.max[i]));
        }
      }
      return out;
    }
    case Shape::List: {
      out.max = value.numbers(n, spec.why, AllowedInfinity::Positive);
      for (std::size_t i = 0; i < n; ++i) {
        if (out.max[i] < 0) value.fail_entry(i, negative(out.max[i]) + spec.negative_hint);
      }
      out.min.resize(n);
      for (std::size_t i = 0; i < n; ++i) out.min[i] = -out.max[i];
      return out;
    }
    case Shape::Number: {
      // One symmetric limit for every entry: `30` is `[30, 30, ...]`.
      const double limit = value.number(AllowedInfinity::Positive);
      if (limit < 0) value.fail(negative(limit) + spec.negative_hint);
      out.min.assign(n, -limit);
      out.max.assign(n, limit);
      return out;
    }
    case Shape::Other:
      break;
  }
  value.fail_shape();
  throw std::logic_error("limits::Value::fail_shape returned");  // a front end broke its contract
}

}  // namespace ftforce::limits
