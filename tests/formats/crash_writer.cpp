// Test helper, not installed: writes frames of a sample trajectory in a loop and prints
// "frame K" on stdout (flushed) after each write_frame returns, so a test that SIGKILLs it
// knows how many frames were complete. Usage: crash_writer FILE N FRAMES [--reopen KEEP]

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "gran/formats/trajectory_writer.hpp"
#include "sample_trajectory.hpp"

int main(int argc, char** argv) {
  if (argc != 4 && argc != 6) {
    std::fprintf(stderr, "usage: crash_writer FILE N FRAMES [--reopen KEEP]\n");
    return 2;
  }
  try {
    const std::string path = argv[1];
    const auto n = static_cast<std::size_t>(std::stoul(argv[2]));
    const auto frames = static_cast<std::size_t>(std::stoul(argv[3]));
    using gran::formats::TrajectoryWriter;
    TrajectoryWriter writer =
        argc == 6 ? TrajectoryWriter::reopen(path, std::stoul(argv[5]))
                  : TrajectoryWriter::create(path, gran::formats::testing::sample_header(n));
    for (std::size_t k = writer.frames_written(); k < frames; ++k) {
      gran::formats::testing::write_crash_frame(writer, n, k);
      std::printf("frame %zu\n", k + 1);
      std::fflush(stdout);
    }
    writer.close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "crash_writer: %s\n", e.what());
    return 1;
  }
  return 0;
}
