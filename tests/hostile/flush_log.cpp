// LD_PRELOAD shim for kill tests, not installed.
//
// After every H5Fflush that returns, appends the writer's committed frame count (the extent of
// /particles/disks/position/value, which the writer grows last, after the frame's rows are on
// disk) as one line to $GRAN_FLUSH_LOG. The last line a SIGKILLed writer left is then exactly
// the number of frames it had completed. Flushes of the `.partial` file are not logged: the
// writer builds the file under that name and its first frame is complete once it has been
// renamed into place (the writer flushes it again after that).
//
// With $GRAN_KILL_FRAME = F and $GRAN_KILL_WRITE = W, the process also SIGKILLs itself right
// after the W-th pwrite (counted from 1) that follows the flush completing frame F - 1, that
// is, inside the writing of frame F: a kill at an exact point of a frame instead of a random
// moment (F = 0 counts from the start of the process).

#include <dlfcn.h>
#include <fcntl.h>
#include <hdf5.h>
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace {
using Flush = herr_t (*)(hid_t, H5F_scope_t);
using Pwrite = ssize_t (*)(int, const void*, size_t, off_t);

long environment_number(const char* name) {
  const char* value = std::getenv(name);
  return value ? std::strtol(value, nullptr, 10) : -1;
}

const long kill_frame = environment_number("GRAN_KILL_FRAME");
const long kill_write = environment_number("GRAN_KILL_WRITE");
bool counting = kill_frame == 0;
long writes_counted = 0;

void log_frames(hid_t object) {
  static int fd = [] {
    const char* path = std::getenv("GRAN_FLUSH_LOG");
    return path ? open(path, O_WRONLY | O_CREAT | O_APPEND, 0644) : -1;
  }();
  char file_name[4096];
  const ssize_t name_length = H5Fget_name(object, file_name, sizeof file_name);
  const char suffix[] = ".partial";
  if (name_length >= static_cast<ssize_t>(sizeof suffix) &&
      std::strcmp(file_name + name_length - (sizeof suffix - 1), suffix) == 0) {
    return;
  }
  const char* name = "/particles/disks/position/value";
  if (H5Lexists(object, "/particles", H5P_DEFAULT) <= 0 ||
      H5Lexists(object, "/particles/disks", H5P_DEFAULT) <= 0 ||
      H5Lexists(object, "/particles/disks/position", H5P_DEFAULT) <= 0 ||
      H5Lexists(object, name, H5P_DEFAULT) <= 0) {
    return;
  }
  const hid_t dataset = H5Dopen2(object, name, H5P_DEFAULT);
  if (dataset < 0) return;
  const hid_t space = H5Dget_space(dataset);
  hsize_t dims[3] = {0, 0, 0};
  H5Sget_simple_extent_dims(space, dims, nullptr);
  H5Sclose(space);
  H5Dclose(dataset);
  if (kill_frame > 0 && static_cast<long>(dims[0]) == kill_frame) counting = true;
  if (fd < 0) return;
  char line[32];
  const int length =
      std::snprintf(line, sizeof line, "%llu\n", static_cast<unsigned long long>(dims[0]));
  if (length > 0) (void)!write(fd, line, static_cast<std::size_t>(length));
}
}  // namespace

extern "C" herr_t H5Fflush(hid_t object, H5F_scope_t scope) {
  static const auto real = reinterpret_cast<Flush>(dlsym(RTLD_NEXT, "H5Fflush"));
  const herr_t status = real(object, scope);
  if (status >= 0) log_frames(object);
  return status;
}

extern "C" ssize_t pwrite(int fd, const void* data, size_t size, off_t offset) {
  static const auto real = reinterpret_cast<Pwrite>(dlsym(RTLD_NEXT, "pwrite"));
  const ssize_t written = real(fd, data, size, offset);
  if (counting && kill_write > 0 && ++writes_counted == kill_write) raise(SIGKILL);
  return written;
}
