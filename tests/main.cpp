// SPDX-License-Identifier: MIT
// The only doctest main of the suite (STYLE C7.2): compiled once, linked everywhere.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>
