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

#include <algorithm>
#include <sstream>
#include <string>
#include <string_view>

namespace example_toml {

/// `doc` as TOML text after `comment` as whole-line comments ("# " per line), so what the
/// examples write keeps its notes where the ASCII check allows any text.
inline std::string toml_text(const toml::table& doc, std::string_view comment) {
  std::ostringstream os;
  for (std::size_t pos = 0; pos < comment.size();) {
    const std::size_t eol = std::min(comment.find('\n', pos), comment.size());
    os << "# " << comment.substr(pos, eol - pos) << "\n";
    pos = eol + 1;
  }
  os << toml::toml_formatter(doc, toml::format_flags::none) << "\n";
  return os.str();
}

}  // namespace example_toml
