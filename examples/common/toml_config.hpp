// SPDX-License-Identifier: MIT
/// \file toml++ as the examples use it: header-only, with floats printed by std::to_chars
/// (shortest round-trip form; its default on GCC is max_digits10 digits through a stream,
/// exact but 0.05 reads 0.050000000000000003), plus the ASCII check every reader runs before
/// toml++ parses (toml_ascii.hpp). Include this instead of <toml++/toml.h>.
#pragma once
#ifndef TOML_HEADER_ONLY
#define TOML_HEADER_ONLY 1
#endif
#ifndef TOML_FLOAT_CHARCONV
#define TOML_FLOAT_CHARCONV 1
#endif
#include <toml++/toml.h>

#include "toml_ascii.hpp"
