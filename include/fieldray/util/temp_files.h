// Temporary files that a signal must not leave behind. Outputs are staged beside their
// targets (".NAME.tmpPID") and renamed into place; a Ctrl-C, SIGTERM or SIGHUP in between
// would leave the stage file. While a TemporaryFileGuard lives, its path is in a small
// process-wide table that the handler installed by removeTemporaryFilesOnSignal() unlinks
// before the signal's default action ends the process.
//
// The table is fieldray's one global: a signal handler can reach nothing but static
// storage, and it may only call async-signal-safe functions (unlink, signal, raise), so the
// table is a fixed array of atomic pointers, never resized.
#pragma once

#include <string>

namespace fieldray {

/// Registers `path` for removal on a signal for the guard's lifetime. Does not delete the
/// file itself: the writer renames or removes it and then lets the guard go.
class TemporaryFileGuard {
 public:
  explicit TemporaryFileGuard(const std::string& path);
  ~TemporaryFileGuard();
  TemporaryFileGuard(const TemporaryFileGuard&) = delete;
  TemporaryFileGuard& operator=(const TemporaryFileGuard&) = delete;

 private:
  int slot_ = -1;  ///< index in the table, or -1 when the table was full
};

/// A folder of this process's own under the system's temporary folder, made by mkdtemp (mode
/// 0700, a random name) and removed with its contents when this goes out of scope. Files
/// written into it cannot be redirected by another user: a predictable name in the shared
/// /tmp can be a planted symbolic link.
class PrivateFolder {
 public:
  PrivateFolder();
  ~PrivateFolder();
  PrivateFolder(const PrivateFolder&) = delete;
  PrivateFolder& operator=(const PrivateFolder&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// Installs the handler for SIGINT, SIGTERM and SIGHUP (the command line does, once, in main;
/// a library user keeps its own handlers). Signals that are ignored stay ignored.
void removeTemporaryFilesOnSignal();

}  // namespace fieldray
