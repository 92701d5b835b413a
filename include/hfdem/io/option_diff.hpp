// SPDX-License-Identifier: MIT
/// \file The options a refused checkpoint differs in (issue 23 item 4): checkpoints store the
/// options that change the results as a text of `name=value` words separated by spaces
/// (hydraulic_fracture::params_text, the examples' run.options); a restart with other options
/// is refused naming each option that differs, with the checkpoint's value and this run's,
/// instead of printing both texts for the user to compare.
#pragma once
#include <algorithm>
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace hfdem::io {

namespace detail {
/// The `name=value` words of an options text, in order (a word without '=' is a name with an
/// empty value; separators: spaces, tabs, newlines, commas).
inline std::vector<std::pair<std::string, std::string>> option_words(std::string_view text) {
  std::vector<std::pair<std::string, std::string>> out;
  std::size_t i = 0;
  auto sep = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == ','; };
  while (i < text.size()) {
    while (i < text.size() && sep(text[i])) ++i;
    std::size_t j = i;
    while (j < text.size() && !sep(text[j])) ++j;
    if (j > i) {
      const std::string_view w = text.substr(i, j - i);
      const std::size_t eq = w.find('=');
      out.emplace_back(std::string(w.substr(0, eq)), eq == std::string_view::npos ? "" : std::string(w.substr(eq + 1)));
    }
    i = j;
  }
  return out;
}
}  // namespace detail

/// \brief "name: checkpoint A, this run B; ..." for every option name whose values differ
/// between the two texts (an option given several times, e.g. one value per micro-parameter,
/// compares as the list of its values; "(none)" where a text does not have it). Names in the
/// order they first appear (checkpoint first). Empty when the texts have the same options.
inline std::string describe_option_differences(std::string_view checkpoint, std::string_view this_run) {
  const auto a = detail::option_words(checkpoint), b = detail::option_words(this_run);
  std::vector<std::string> names;
  for (const auto* v : {&a, &b})
    for (const auto& [n, x] : *v)
      if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
  auto values = [](const std::vector<std::pair<std::string, std::string>>& v, const std::string& n) {
    std::string s;
    for (const auto& [k, x] : v)
      if (k == n) s += (s.empty() ? "" : ",") + x;
    return s;
  };
  auto has = [](const std::vector<std::pair<std::string, std::string>>& v, const std::string& n) {
    return std::any_of(v.begin(), v.end(), [&](const auto& w) { return w.first == n; });
  };
  std::string out;
  for (const auto& n : names) {
    const std::string x = values(a, n), y = values(b, n);
    if (has(a, n) == has(b, n) && x == y) continue;
    out += (out.empty() ? "" : "; ") + n + ": checkpoint " + (has(a, n) ? x : "(none)") + ", this run " +
           (has(b, n) ? y : "(none)");
  }
  return out;
}

}  // namespace hfdem::io
