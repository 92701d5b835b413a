// SPDX-License-Identifier: MIT
/// \file Build switches and the internal assertion macro.
#pragma once
#include <cstdio>
#include <cstdlib>

#ifndef HFDEM_ASSERT
#ifdef NDEBUG
#define HFDEM_ASSERT(cond) ((void)0)
#else
#define HFDEM_ASSERT(cond)                                                              \
  ((cond) ? (void)0                                                                     \
          : (std::fprintf(stderr, "hfdem assertion failed: %s (%s:%d)\n", #cond, __FILE__, \
                          __LINE__),                                                    \
             std::abort()))
#endif
#endif
