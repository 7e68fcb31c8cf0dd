#pragma once
// A helper program (h5repack for repack, ffmpeg for movie) run as a child that dies with this
// process: a gran-analyze stopped by a signal, or killed, leaves no helper writing on.

#include <sys/types.h>

#include <string>
#include <vector>

namespace gran::formats {

/// Starts `argv` (argv[0] a path, or a name searched on PATH) with its stdin, stdout and stderr
/// on `in`, `out` and `err` (-1: this process's own). The child gets SIGKILL when this process
/// ends (PR_SET_PDEATHSIG). If the program cannot be run, the child writes
/// "cannot run: <reason>" to its stderr and exits with status 127. Throws std::system_error
/// if fork fails.
pid_t start_child(const std::vector<std::string>& argv, int in, int out, int err);

}  // namespace gran::formats
