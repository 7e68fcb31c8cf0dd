#include "gran/formats/removed_on_signal.hpp"

#include <unistd.h>

#include <csignal>
#include <cstring>
#include <stdexcept>
#include <string>

namespace gran::formats {

namespace {

// What the signal handler needs, set before it is installed (it may only call unlink).
constexpr std::size_t max_paths = 4;
char removed[max_paths][4096];
std::size_t armed_paths = 0;
struct sigaction previous_sigint {};
struct sigaction previous_sigterm {};
bool armed = false;

extern "C" void remove_then_chain(int signal) {
  for (std::size_t k = 0; k < armed_paths; ++k) ::unlink(removed[k]);
  const struct sigaction& previous = signal == SIGINT ? previous_sigint : previous_sigterm;
  if (previous.sa_handler == SIG_IGN) return;
  if (previous.sa_handler == SIG_DFL || (previous.sa_flags & SA_SIGINFO) != 0) {
    ::sigaction(signal, &previous, nullptr);
    ::raise(signal);
    return;
  }
  previous.sa_handler(signal);
}

}  // namespace

RemovedOnSignal::RemovedOnSignal(const std::vector<std::filesystem::path>& paths) {
  if (armed || paths.size() > max_paths) {
    throw std::logic_error("RemovedOnSignal: one guard of at most 4 files at a time");
  }
  for (std::size_t k = 0; k < paths.size(); ++k) {
    const std::string text = paths[k].string();
    if (text.size() >= sizeof removed[k]) {
      throw std::invalid_argument(text + ": the path is too long to be removed on a signal");
    }
    std::memcpy(removed[k], text.c_str(), text.size() + 1);
  }
  armed_paths = paths.size();
  struct sigaction action {};
  action.sa_handler = remove_then_chain;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGINT, &action, &previous_sigint);
  ::sigaction(SIGTERM, &action, &previous_sigterm);
  armed = true;
}

RemovedOnSignal::~RemovedOnSignal() {
  ::sigaction(SIGINT, &previous_sigint, nullptr);
  ::sigaction(SIGTERM, &previous_sigterm, nullptr);
  armed_paths = 0;
  armed = false;
}

}  // namespace gran::formats
