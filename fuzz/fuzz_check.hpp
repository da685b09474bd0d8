#pragma once
// What the libFuzzer targets of fuzz/ share: FUZZ_CHECK, an invariant that stops the run.
// A broken invariant prints what broke and aborts, which libFuzzer reports as a crash and
// saves the input as an artifact (scripts/fuzz.sh; docs/robustness.md, "Fuzzing").
#include <cmath>
#include <cstdio>
#include <cstdlib>

#define FUZZ_CHECK(cond, what)                                                              \
  do {                                                                                      \
    if (!(cond)) {                                                                          \
      std::fprintf(stderr, "FUZZ_CHECK failed at %s:%d: %s (%s)\n", __FILE__, __LINE__,     \
                   #cond, what);                                                            \
      std::abort();                                                                         \
    }                                                                                       \
  } while (0)

/// True when AFM_FUZZ_VERBOSE is set: the targets then print why an input was rejected, to
/// check by hand that seeds reach the readers' depths (run a target on files, not folders).
inline bool fuzz_verbose() {
  static const bool verbose = std::getenv("AFM_FUZZ_VERBOSE") != nullptr;
  return verbose;
}
