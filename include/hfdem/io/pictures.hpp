// SPDX-License-Identifier: MIT
/// \file End-of-run pictures: runs `tools/hfdem_plots.py <subcommand> ...` with a Python that
/// has matplotlib, or, when there is none, says so on stderr together with the command to run
/// later. The interpreter comes from the `HFDEM_PYTHON` environment variable, else the
/// `HFDEM_PYTHON` compile definition, else `python3`; the script from `HFDEM_TOOLS` (its
/// directory), else `HFDEM_SOURCE_DIR "/tools"`.
#pragma once
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace hfdem::io {

struct picture_options {
  std::string python = {};  ///< interpreter; empty = environment / compile definition / python3
  std::string script = {};  ///< path of hfdem_plots.py; empty = HFDEM_TOOLS / HFDEM_SOURCE_DIR
  bool quiet = false;       ///< no message on stderr
};

namespace detail {
inline std::string shell_quote(const std::string& s) {
  std::string q(1, '\'');
  for (char c : s) {
    if (c == '\'') q.append("'\\''");
    else q.push_back(c);
  }
  q.push_back('\'');
  return q;
}
inline std::string picture_python(const picture_options& o) {
  if (!o.python.empty()) return o.python;
  if (const char* e = std::getenv("HFDEM_PYTHON"); e && *e) return e;
#ifdef HFDEM_PYTHON
  return HFDEM_PYTHON;
#else
  return "python3";
#endif
}
inline std::string picture_script(const picture_options& o) {
  if (!o.script.empty()) return o.script;
  if (const char* e = std::getenv("HFDEM_TOOLS"); e && *e) return std::string(e) + "/hfdem_plots.py";
#ifdef HFDEM_SOURCE_DIR
  return std::string(HFDEM_SOURCE_DIR) + "/tools/hfdem_plots.py";
#else
  return "tools/hfdem_plots.py";
#endif
}
}  // namespace detail

/// True if `python` can import matplotlib.
inline bool python_has_matplotlib(const std::string& python) {
  const std::string cmd = detail::shell_quote(python) + " -c 'import matplotlib' >/dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

/// \brief Runs `hfdem_plots.py args...`; returns true if the picture was made. Without a
/// usable Python (or if the script fails) prints why and the command line, returns false.
inline bool make_picture(const std::vector<std::string>& args, const picture_options& opt = {}) {
  const std::string py = detail::picture_python(opt);
  std::string cmd = detail::shell_quote(py);
  cmd.push_back(' ');
  cmd.append(detail::shell_quote(detail::picture_script(opt)));
  for (const auto& a : args) {
    cmd.push_back(' ');
    cmd.append(detail::shell_quote(a));
  }
  if (!python_has_matplotlib(py)) {
    if (!opt.quiet)
      std::fprintf(stderr,
                   "hfdem: pictures skipped: '%s' cannot import matplotlib (Debian: apt install "
                   "python3-matplotlib). Make them later with:\n  %s\n",
                   py.c_str(), cmd.c_str());
    return false;
  }
  const int rc = std::system((cmd + (opt.quiet ? " >/dev/null 2>&1" : " >&2")).c_str());
  if (rc != 0 && !opt.quiet) std::fprintf(stderr, "hfdem: picture command failed (%d):\n  %s\n", rc, cmd.c_str());
  return rc == 0;
}

}  // namespace hfdem::io
