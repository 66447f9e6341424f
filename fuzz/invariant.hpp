// fuzz/invariant.hpp — how a fuzz target reports a broken invariant: one line on stderr,
// "<target>: invariant: <condition>: <detail>", then a trap, which libFuzzer records as a
// crash with the input that caused it. Each target defines FTFORCE_FUZZ_TARGET (its name)
// before including this.
#pragma once

#include <cstdio>
#include <string>

[[noreturn]] inline void violated(const char* what, const std::string& detail = {}) {
  std::fprintf(stderr, "%s: invariant: %s%s%s\n", FTFORCE_FUZZ_TARGET, what, detail.empty() ? "" : ": ",
               detail.c_str());
  std::fflush(stderr);
  __builtin_trap();
}

/// FUZZ_CHECK(condition) or FUZZ_CHECK(condition, detail): traps unless condition holds.
#define FUZZ_CHECK(cond, ...)                                 \
  do {                                                        \
    if (!(cond)) violated(#cond __VA_OPT__(, ) __VA_ARGS__);  \
  } while (false)
