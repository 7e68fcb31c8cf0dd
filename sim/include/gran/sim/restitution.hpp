#pragma once
// Coefficient of normal restitution e(u) as a function of the approach speed u (v0 units).
// Paper eq. 1: e(u) = 1 - B u^beta for u < v0, e = epsilon for u >= v0, B = (1 - epsilon)
// v0^-beta; also a constant e and the elastic case. See docs/physics.md.

#include <cmath>
#include <string>

namespace gran::sim {

enum class RestitutionModel { paper, constant, elastic };

/// "paper" | "constant" | "elastic"; throws std::invalid_argument naming --restitution.
RestitutionModel parse_restitution_model(const std::string& name);
std::string to_string(RestitutionModel model);

class Restitution {
 public:
  /// epsilon in [0, 1] (dimensionless), beta > 0 (dimensionless), v0 > 0 (v0 units). For
  /// `constant`, e = epsilon always; `elastic` ignores the numbers. Throws
  /// std::invalid_argument naming --epsilon / --beta / --v0.
  Restitution(RestitutionModel model, double epsilon, double beta, double v0);
  Restitution() : Restitution(RestitutionModel::elastic, 1.0, 0.75, 1.0) {}

  /// e(u) for u >= 0, in [0, 1].
  [[nodiscard]] double operator()(double u) const {
    switch (model_) {
      case RestitutionModel::elastic:
        return 1.0;
      case RestitutionModel::constant:
        return epsilon_;
      case RestitutionModel::paper:
        if (u >= v0_) return epsilon_;
        // u^(3/4) = sqrt(u sqrt(u)): two square roots instead of pow for the paper's beta.
        return 1.0 - b_ * (three_quarters_ ? std::sqrt(u * std::sqrt(u)) : std::pow(u, beta_));
    }
    return 1.0;
  }

  [[nodiscard]] RestitutionModel model() const { return model_; }
  [[nodiscard]] double epsilon() const { return epsilon_; }
  [[nodiscard]] double beta() const { return beta_; }
  [[nodiscard]] double v0() const { return v0_; }

 private:
  RestitutionModel model_;
  double epsilon_, beta_, v0_;
  double b_;  ///< B = (1 - epsilon) v0^-beta, v0^-beta
  bool three_quarters_;
};

}  // namespace gran::sim
