// SPDX-License-Identifier: MIT
/// \file The exit status of every example (docs/failure.md), and `run_main`, which runs an
/// example's body and turns what it throws into that status and one message on stderr:
///   0 done; 2 bad input (flags, files, values; a refused checkpoint); 3 the simulation failed
///   (NaN, a run that cannot continue, an acceptance check not met); 4 I/O failure (disk full,
///   permission, a locked output folder); 5 stopped on request (--stop-after-*) with a
///   checkpoint to restart from.
/// The exception types are the library's (core/error.hpp, io/error.hpp); the order of the
/// catch clauses matters because io_error derives from simulation_error.
#pragma once
#include <CLI/CLI.hpp>

#include <hfdem/core/error.hpp>
#include <hfdem/io/error.hpp>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <new>
#include <stdexcept>
#include <string>

namespace example_exit {

enum status : int {
  done = 0,
  bad_input = 2,
  simulation_failed = 3,
  io_failure = 4,
  stopped = 5,
};

/// What parse() returns when the program goes on.
inline constexpr int go_on = -1;

/// Parses the command line: go_on, or the status to exit with at once. --help prints the
/// help (0); any parse or check error (unknown flag, missing value, a value outside its range)
/// prints CLI11's message, which starts with the flag, and gives bad_input.
inline int parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? done : bad_input;
  }
  return go_on;
}

/// The status of the exception being handled (call it in a catch block), after one message
/// on stderr prefixed with `name`: invalid_parameter / invalid_argument and checkpoint_error
/// -> bad_input; io_error and filesystem_error -> io_failure; simulation_error, bad_alloc and
/// anything else -> simulation_failed.
inline int status_of_current_exception(const char* name) {
  auto say = [&](const char* what, const std::exception& e) { std::fprintf(stderr, "%s: %s%s\n", name, what, e.what()); };
  try {
    throw;
  } catch (const hfdem::io::checkpoint_error& e) {  // before io_error, its base
    say("", e);
    return bad_input;
  } catch (const hfdem::io::io_error& e) {  // before simulation_error, its base
    say("", e);
    return io_failure;
  } catch (const std::filesystem::filesystem_error& e) {
    say("", e);
    return io_failure;
  } catch (const std::invalid_argument& e) {  // hfdem::invalid_parameter too
    say("", e);
    return bad_input;
  } catch (const hfdem::simulation_error& e) {
    say("", e);
    return simulation_failed;
  } catch (const std::bad_alloc& e) {
    say("out of memory: ", e);
    return simulation_failed;
  } catch (const std::exception& e) {
    say("", e);
    return simulation_failed;
  } catch (...) {
    std::fprintf(stderr, "%s: unknown failure\n", name);
    return simulation_failed;
  }
}

/// Runs `body()`, which returns the exit status, and maps what it throws to a status
/// (status_of_current_exception).
template <class Body>
int run_main(const char* name, Body&& body) {
  try {
    return body();
  } catch (...) {
    return status_of_current_exception(name);
  }
}

}  // namespace example_exit
