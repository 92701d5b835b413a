// SPDX-License-Identifier: MIT
/// \file Whole-file atomic replacement: the content goes to `<path>.tmp`, is flushed (and
/// fsync'ed unless switched off), then renamed over `<path>`, so a reader, or a run that
/// crashed halfway, only ever sees the old file or the complete new one. Optionally the
/// previous file is kept as `<path>.prev` (checkpoints). POSIX (rename, link, fsync).
#pragma once
#include <hfdem/io/error.hpp>

#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

#include <fcntl.h>
#include <unistd.h>

namespace hfdem::io {

/// How write_file_atomic() commits the new file.
struct atomic_options {
  /// fsync the temporary file before the rename and the directory after it (durable
  /// across a power cut; costs a few ms on a disk, nothing on tmpfs).
  bool fsync = true;
  /// Keep the file being replaced as `<path>.prev` (replacing an older `.prev`). The
  /// `.prev` is made (hard link, else copy) only after the new content is complete, so at
  /// every moment `<path>` holds a complete file.
  bool keep_previous = false;
};

/// The temporary file write_file_atomic() writes before the rename.
inline std::string temporary_path(const std::string& path) { return path + ".tmp"; }
/// The previous generation kept with atomic_options::keep_previous.
inline std::string previous_path(const std::string& path) { return path + ".prev"; }

namespace detail {
inline void fsync_directory_of(const std::string& path) {
  std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (dir.empty()) dir = ".";
  const int fd = ::open(dir.c_str(), O_RDONLY);
  if (fd < 0) return;  // not fatal: the rename itself has happened
  (void)::fsync(fd);
  (void)::close(fd);
}

inline void keep_previous_generation(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return;
  const std::string prev = previous_path(path);
  if (::unlink(prev.c_str()) != 0 && errno != ENOENT) throw_io("remove old previous file", prev);
  if (::link(path.c_str(), prev.c_str()) == 0) return;
  // File systems without hard links: copy instead (still before the rename).
  std::filesystem::copy_file(path, prev, std::filesystem::copy_options::overwrite_existing, ec);
  if (ec) throw_io("keep previous file as", prev, ec.value());
}
}  // namespace detail

/// \brief Writes `path` atomically: `fill(FILE*)` writes the content into `<path>.tmp`,
/// which is then flushed, synced and renamed over `path`.
/// If `fill` throws or any step fails, the temporary file is removed, `path` (and its
/// `.prev`) are left as they were, and the exception propagates (io_error for I/O failures).
inline void write_file_atomic(const std::string& path, const std::function<void(std::FILE*)>& fill,
                              atomic_options opt = {}) {
  const std::string tmp = temporary_path(path);
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) detail::throw_io("create temporary file", tmp);
  auto abandon = [&] {
    std::fclose(f);
    std::remove(tmp.c_str());
  };
  try {
    fill(f);
  } catch (...) {
    abandon();
    throw;
  }
  if (std::ferror(f) != 0 || std::fflush(f) != 0) {
    const int err = errno;
    abandon();
    detail::throw_io("write", tmp, err);
  }
  if (opt.fsync && ::fsync(::fileno(f)) != 0 && errno != EINVAL && errno != EROFS) {
    const int err = errno;
    abandon();
    detail::throw_io("sync", tmp, err);
  }
  if (std::fclose(f) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    detail::throw_io("close", tmp, err);
  }
  try {
    if (opt.keep_previous) detail::keep_previous_generation(path);
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    detail::throw_io("rename '" + tmp + "' to", path, err);
  }
  if (opt.fsync) detail::fsync_directory_of(path);
}

/// Writes a string as the whole content of `path`, atomically.
inline void write_file_atomic(const std::string& path, std::string_view content, atomic_options opt = {}) {
  write_file_atomic(
      path,
      [&](std::FILE* f) {
        if (!content.empty() && std::fwrite(content.data(), 1, content.size(), f) != content.size())
          detail::throw_io("write", temporary_path(path));
      },
      opt);
}

/// Reads a whole file into a string (binary-safe); io_error if it cannot be read.
inline std::string read_file(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) detail::throw_io("open", path);
  std::string out;
  char buf[1 << 16];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, n);
  const bool bad = std::ferror(f) != 0;
  std::fclose(f);
  if (bad) detail::throw_io("read", path);
  return out;
}

}  // namespace hfdem::io
