#include "gran/sim/restitution.hpp"

#include <stdexcept>

namespace gran::sim {

RestitutionModel parse_restitution_model(const std::string& name) {
  if (name == "paper") return RestitutionModel::paper;
  if (name == "constant") return RestitutionModel::constant;
  if (name == "elastic") return RestitutionModel::elastic;
  throw std::invalid_argument("--restitution: expected paper, constant or elastic, found '" + name +
                              "'");
}

std::string to_string(RestitutionModel model) {
  switch (model) {
    case RestitutionModel::paper:
      return "paper";
    case RestitutionModel::constant:
      return "constant";
    case RestitutionModel::elastic:
      return "elastic";
  }
  return "elastic";
}

Restitution::Restitution(RestitutionModel model, double epsilon, double beta, double v0)
    : model_(model), epsilon_(epsilon), beta_(beta), v0_(v0), b_(0.0), three_quarters_(false) {
  if (!(epsilon >= 0.0 && epsilon <= 1.0)) {
    throw std::invalid_argument("--epsilon: expected a restitution coefficient in [0, 1], found " +
                                std::to_string(epsilon));
  }
  if (!(beta > 0.0) || !std::isfinite(beta)) {
    throw std::invalid_argument("--beta: expected a positive exponent, found " +
                                std::to_string(beta));
  }
  if (!(v0 > 0.0) || !std::isfinite(v0)) {
    throw std::invalid_argument("--v0: expected a positive velocity scale, found " +
                                std::to_string(v0));
  }
  b_ = (1.0 - epsilon) * std::pow(v0, -beta);
  three_quarters_ = beta == 0.75;
}

}  // namespace gran::sim
