#pragma once
// How the shared trajectory pass (trajectory_pass.hpp) runs an analysis, the same for every
// analysis config: worker threads, partial results and merging.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace gran::analysis {

struct PassOptions {
  std::size_t threads = 1;  ///< --threads: worker threads per input file, >= 1
  /// --partial: write the accumulated samples of every input (formats/partial_result.hpp)
  /// instead of tables, for gran-analyze merge.
  bool partial = false;
  /// The analysis's arguments after the program name, stored in a partial result so that
  /// merge can replay them.
  std::vector<std::string> arguments;
  /// merge: the partial results whose samples stand for the frames of the inputs.
  std::vector<std::filesystem::path> parts;
};

}  // namespace gran::analysis
