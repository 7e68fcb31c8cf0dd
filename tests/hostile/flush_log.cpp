// LD_PRELOAD shim for kill tests, not installed: after every H5Fflush that returns, appends the
// writer's committed frame count (the extent of /particles/disks/position/step, which the
// writer grows last, after the frame's rows are on disk) as one line to $GRAN_FLUSH_LOG. The
// last line a SIGKILLed writer left is then exactly the number of frames it had completed.

#include <dlfcn.h>
#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>

namespace {
using Flush = herr_t (*)(hid_t, H5F_scope_t);

void log_frames(hid_t object) {
  static int fd = [] {
    const char* path = std::getenv("GRAN_FLUSH_LOG");
    return path ? open(path, O_WRONLY | O_CREAT | O_APPEND, 0644) : -1;
  }();
  if (fd < 0) return;
  const char* name = "/particles/disks/position/step";
  if (H5Lexists(object, "/particles", H5P_DEFAULT) <= 0 ||
      H5Lexists(object, "/particles/disks", H5P_DEFAULT) <= 0 ||
      H5Lexists(object, "/particles/disks/position", H5P_DEFAULT) <= 0 ||
      H5Lexists(object, name, H5P_DEFAULT) <= 0) {
    return;
  }
  const hid_t dataset = H5Dopen2(object, name, H5P_DEFAULT);
  if (dataset < 0) return;
  const hid_t space = H5Dget_space(dataset);
  hsize_t dims[1] = {0};
  H5Sget_simple_extent_dims(space, dims, nullptr);
  H5Sclose(space);
  H5Dclose(dataset);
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
