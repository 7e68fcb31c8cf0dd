#include "gran/formats/child_process.hpp"

#include <sys/prctl.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <system_error>

namespace gran::formats {

pid_t start_child(const std::vector<std::string>& argv, int in, int out, int err) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the parent ended before prctl
    if (in >= 0) ::dup2(in, STDIN_FILENO);
    if (out >= 0) ::dup2(out, STDOUT_FILENO);
    if (err >= 0) ::dup2(err, STDERR_FILENO);
    ::execvp(args.front(), args.data());
    const std::string said = std::string("cannot run: ") + std::strerror(errno) + "\n";
    (void)!::write(STDERR_FILENO, said.c_str(), said.size());
    ::_exit(127);
  }
  if (pid < 0) throw std::system_error(errno, std::generic_category(), "fork for " + argv.front());
  return pid;
}

}  // namespace gran::formats
