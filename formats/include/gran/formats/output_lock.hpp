#pragma once
// The lock of an output name: one writer at a time per output. gran-sim holds it from before
// anything is written (the stale `.partial` removed, equilibration) until its file is closed,
// and a fresh run, --overwrite and --resume of the same output all take it, so that none of
// them destroys or interleaves with a run in progress. How it works and where it cannot work
// (file systems without locks): data-schema/on-disk.md, "One writer per output".

#include <filesystem>
#include <stdexcept>
#include <string>

namespace gran::formats {

/// The writer holding a lock, as it recorded itself in the lock file.
struct LockHolder {
  long pid = 0;      ///< 0: not recorded (the holder had not written it yet)
  std::string host;  ///< gethostname() of the holder
  /// "process 1234 on host node17", or "a process whose pid is not recorded yet".
  [[nodiscard]] std::string describe() const;
};

/// Thrown by OutputLock::acquire when another writer holds the lock.
class OutputBusy : public std::runtime_error {
 public:
  OutputBusy(std::filesystem::path lock_file, LockHolder holder);
  [[nodiscard]] const std::filesystem::path& lock_file() const { return lock_file_; }
  [[nodiscard]] const LockHolder& holder() const { return holder_; }

 private:
  std::filesystem::path lock_file_;
  LockHolder holder_;
};

/// An exclusive lock on `<output>.lock`, released (and the lock file removed) by the destructor.
/// The lock is an open-file-description lock (fcntl F_OFD_SETLK) on the whole lock file: the
/// kernel drops it when its holder exits in any way, SIGKILL included, so a lock file left by a
/// killed writer is taken over by the next one; two locks in one process exclude each other.
class OutputLock {
 public:
  /// `<output>.lock`; a symbolic link as the last component of `output` is resolved first, so
  /// that a link and its target share one lock.
  static std::filesystem::path lock_file_of(const std::filesystem::path& output);

  /// Takes the lock of `output`. Throws OutputBusy naming the holder if another writer has it,
  /// and FormatError naming the lock file if it cannot be created or locked. On a file system
  /// that has no locks (the lock call fails with ENOSYS, ENOLCK or EOPNOTSUPP, e.g. Lustre
  /// mounted without `flock`) the lock is taken but excludes nobody: `enforced()` is false.
  static OutputLock acquire(const std::filesystem::path& output);

  OutputLock(OutputLock&& other) noexcept;
  OutputLock& operator=(OutputLock&& other) noexcept;
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;
  ~OutputLock();

  [[nodiscard]] const std::filesystem::path& lock_file() const { return file_; }
  [[nodiscard]] bool enforced() const { return why_not_.empty(); }
  /// Why the lock excludes nobody (the file system's refusal), or empty.
  [[nodiscard]] const std::string& why_not() const { return why_not_; }

  /// Removes the lock file and drops the lock (done by the destructor).
  void release() noexcept;

 private:
  OutputLock(int fd, std::filesystem::path file, std::string why_not);
  int fd_ = -1;
  std::filesystem::path file_;
  std::string why_not_;
};

}  // namespace gran::formats
