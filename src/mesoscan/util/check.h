// Internal invariants: a failed check is a bug in mesoscan, never bad user
// input (that is an InputError, see error.h).
#pragma once

#include <cstdio>
#include <cstdlib>

#define MESO_CHECK(cond)                                                    \
  do {                                                                      \
    if (!(cond)) {                                                          \
      std::fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, \
                   #cond);                                                  \
      std::abort();                                                         \
    }                                                                       \
  } while (false)
