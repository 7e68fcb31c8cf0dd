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

void write_per_input_results(
    const std::string& kind, const std::string& command_line,
    const std::vector<std::filesystem::path>& inputs, const std::filesystem::path& output,
    const std::string& table,
    const std::function<formats::ResultTable(const std::filesystem::path&, std::size_t)>& make,
    std::ostream& summary) {
  formats::ResultSet results;
  results.kind = kind;
  results.provenance = result_provenance(command_line, inputs);
  for (std::size_t k = 0; k < inputs.size(); ++k) results.tables.push_back(make(inputs[k], k));
  formats::write_results(output, results);
  summary << "wrote " << output.string() << " (" << results.tables.size() << " table(s) run<k>/"
          << table << ")\n";
}

}  // namespace gran::analysis
