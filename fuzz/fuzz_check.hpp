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
