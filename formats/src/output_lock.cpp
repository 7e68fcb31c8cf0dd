// OutputLock (output_lock.hpp): an open-file-description lock on `<output>.lock`.
//
// Why fcntl locks: the Linux NFS client sends them to the server (NFSv4's own lock operations,
// NFSv3 through lockd), so every client of the export sees them, and Lustre does the same under
// its `flock` mount option. Of the fcntl locks, the open-file-description kind (F_OFD_SETLK,
// Linux 3.15): classic POSIX locks (F_SETLK) belong to the process, are dropped when it closes
// any descriptor of the file and never conflict within one process, so two writers in one
// process (a test, a Python session) would not exclude each other; OFD locks conflict between
// any two opens and reach an NFS server as ordinary POSIX locks. The limits are in
// data-schema/on-disk.md, "One writer per output".

#include "gran/formats/output_lock.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <climits>
#include <cstdio>
#include <cstring>
#include <string>
#include <system_error>
#include <thread>
#include <utility>

#include "gran/formats/error.hpp"

namespace gran::formats {

namespace {

std::string reason(int error) {
  return std::string(std::strerror(error)) + " (errno " + std::to_string(error) + ")";
}

/// True if `fd` is the file `path` names now (not one removed or replaced since it was opened).
bool names(int fd, const std::filesystem::path& path) {
  struct stat open_file {};
  struct stat named {};
  return ::fstat(fd, &open_file) == 0 && ::lstat(path.c_str(), &named) == 0 &&
         open_file.st_dev == named.st_dev && open_file.st_ino == named.st_ino;
}

std::string this_host() {
  char name[HOST_NAME_MAX + 1] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}

/// Writes "<pid> <host>\n" into the lock file; false if that failed (a full disk), which leaves
/// the lock held without its record: a refused writer then names no pid.
bool record_holder(int fd) {
  const std::string text = std::to_string(::getpid()) + " " + this_host() + "\n";
  return ::ftruncate(fd, 0) == 0 &&
         ::pwrite(fd, text.data(), text.size(), 0) == static_cast<ssize_t>(text.size());
}

/// The holder's record; the holder writes it right after taking the lock, so an empty file is
/// read again for up to 0.2 s.
LockHolder read_holder(int fd) {
  LockHolder holder;
  for (int attempt = 0; attempt < 20; ++attempt) {
    char text[512] = {};
    const ssize_t size = ::pread(fd, text, sizeof text - 1, 0);
    if (size > 0) {
      long pid = 0;
      char host[256] = {};
      if (std::sscanf(text, "%ld %255s", &pid, host) == 2 && pid > 0) {
        holder.pid = pid;
        holder.host = host;
        return holder;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return holder;
}

}  // namespace

std::string LockHolder::describe() const {
  if (pid <= 0) return "a process whose pid is not recorded yet";
  return "process " + std::to_string(pid) + " on host " + host;
}

OutputBusy::OutputBusy(std::filesystem::path lock_file, LockHolder holder)
    : std::runtime_error(lock_file.string() + ": held by " + holder.describe()),
      lock_file_(std::move(lock_file)),
      holder_(std::move(holder)) {}

std::filesystem::path OutputLock::lock_file_of(const std::filesystem::path& output) {
  // Link by link (a dangling link too, which canonical() does not resolve), as the kernel would.
  std::error_code ec;
  std::filesystem::path target = output;
  for (int hops = 0;
       hops < 40 && std::filesystem::is_symlink(std::filesystem::symlink_status(target, ec));
       ++hops) {
    const std::filesystem::path next = std::filesystem::read_symlink(target, ec);
    if (ec) break;
    target = (next.is_absolute() ? next : target.parent_path() / next).lexically_normal();
  }
  target += ".lock";
  return target;
}

OutputLock OutputLock::acquire(const std::filesystem::path& output) {
  const std::filesystem::path file = lock_file_of(output);
  // A holder removes the lock file before it lets go of the lock: a writer that opened the old
  // file just before and locks it just after holds a lock on a name nobody else sees, and must
  // start again on the file now under that name (if any).
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd < 0) {
      throw WriteError(file.string(),
                       "expected to create or open the output's lock file, found " + reason(errno),
                       0);
    }
    struct flock lock {};
    lock.l_type = F_WRLCK;
    lock.l_whence = SEEK_SET;
    lock.l_start = 0;
    lock.l_len = 0;  // the whole file
    if (::fcntl(fd, F_OFD_SETLK, &lock) != 0) {
      const int error = errno;
      if (error == EAGAIN || error == EACCES) {
        LockHolder holder = read_holder(fd);
        ::close(fd);
        throw OutputBusy(file, std::move(holder));
      }
      if (error == ENOSYS || error == ENOLCK || error == EOPNOTSUPP) {
        record_holder(fd);
        return {fd, file, "the file system refuses locks: " + reason(error)};
      }
      ::close(fd);
      throw WriteError(file.string(),
                       "expected to lock the output's lock file, found " + reason(error), 0);
    }
    if (!names(fd, file)) {
      ::close(fd);
      continue;
    }
    record_holder(fd);
    return {fd, file, ""};
  }
  throw WriteError(file.string(),
                   "expected to lock the output's lock file, found it removed and created again "
                   "100 times while locking it",
                   0);
}

OutputLock::OutputLock(int fd, std::filesystem::path file, std::string why_not)
    : fd_(fd), file_(std::move(file)), why_not_(std::move(why_not)) {}

OutputLock::OutputLock(OutputLock&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)),
      file_(std::move(other.file_)),
      why_not_(std::move(other.why_not_)) {}

OutputLock& OutputLock::operator=(OutputLock&& other) noexcept {
  if (this != &other) {
    release();
    fd_ = std::exchange(other.fd_, -1);
    file_ = std::move(other.file_);
    why_not_ = std::move(other.why_not_);
  }
  return *this;
}

OutputLock::~OutputLock() {
  release();
}

void OutputLock::release() noexcept {
  if (fd_ < 0) return;
  // Removed while still locked (see acquire), and only if it is still this lock's file.
  if (names(fd_, file_)) ::unlink(file_.c_str());
  ::close(fd_);
  fd_ = -1;
}

}  // namespace gran::formats
