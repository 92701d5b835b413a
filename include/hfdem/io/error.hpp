// SPDX-License-Identifier: MIT
/// \file Exceptions of the output layer: `io_error` for a file that cannot be written or
/// read (disk full, missing directory, permission), and `checkpoint_error` for a checkpoint
/// that must be refused (wrong magic, wrong version, truncated, corrupt, missing section).
/// Both derive from `hfdem::simulation_error`: a run that cannot write its state cannot go on.
#pragma once
#include <hfdem/core/error.hpp>

#include <cerrno>
#include <cstring>
#include <string>

namespace hfdem::io {

/// A file could not be opened, written, flushed, renamed or read.
struct io_error : hfdem::simulation_error {
  using hfdem::simulation_error::simulation_error;
};

/// A checkpoint file was refused; the message names the file and the reason.
struct checkpoint_error : io_error {
  using io_error::io_error;
};

namespace detail {
/// "hfdem: cannot <what> '<path>': <strerror(errno)>" as an io_error.
[[noreturn]] inline void throw_io(const std::string& what, const std::string& path, int err = errno) {
  std::string msg = "hfdem: cannot " + what + " '" + path + "'";
  if (err != 0) msg += std::string(": ") + std::strerror(err);
  throw io_error(msg);
}
}  // namespace detail

}  // namespace hfdem::io
