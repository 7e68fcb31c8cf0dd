#include "gran/analysis/provenance.hpp"

#include "gran/formats/version.hpp"

namespace gran::analysis {

formats::Parameters result_provenance(const std::string& command_line,
                                      const std::vector<std::filesystem::path>& inputs) {
  std::string joined;
  for (const auto& p : inputs) {
    if (!joined.empty()) joined += ' ';
    joined += p.string();
  }
  return {{"command_line", command_line},
          {"inputs", joined},
          {"software_version", std::string(formats::software_version)},
          {"git_commit", std::string(formats::git_commit)}};
}

}  // namespace gran::analysis
