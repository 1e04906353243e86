// Seeded random processes for the simulator and the filter's Monte Carlo tests. Header-only, so the
// filter's tests can use it without linking the simulator.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace plans::sim {

// Seeded standard-normal deviates that are the same with every standard library (the algorithm of
// std::normal_distribution is implementation-defined; mt19937_64's sequence is not): Box–Muller on
// 53-bit uniforms in (0, 1). Needed wherever a result is compared against committed numbers, and for
// "the same seed gives the same numbers" on any machine.
class Gaussian {
 public:
  explicit Gaussian(std::uint64_t seed) : rng_(seed) {}
  double operator()() {
    if (have_spare_) {
      have_spare_ = false;
      return spare_;
    }
    const double r = std::sqrt(-2.0 * std::log(uniform()));
    const double a = 2.0 * std::numbers::pi * uniform();
    spare_ = r * std::sin(a);
    have_spare_ = true;
    return r * std::cos(a);
  }
  double uniform() { return (static_cast<double>(rng_() >> 11) + 0.5) * 0x1.0p-53; }  // (0, 1)

 private:
  std::mt19937_64 rng_;
  double spare_ = 0;
  bool have_spare_ = false;
};

// A first-order Gauss–Markov process sampled exactly at its steps, in the filter's own discretisation
// (filter/ekf.hpp, report eq. 29): x ← e^{−dt/τ}·x + w, var(w) = M·(1 − e^{−2dt/τ}). Start it with a
// draw from its steady state (or the filter's initial σ) so that truth and model share statistics.
struct GaussMarkov {
  double tau_s = 3600.0;
  double x = 0;
  // One step of dt_s with steady-state variance m (which may change along the drive, e.g. 1/cos lat).
  double step(double dt_s, double m, Gaussian& n01) {
    const double decay = std::exp(-dt_s / tau_s);
    x = decay * x + std::sqrt(m * (1.0 - decay * decay)) * n01();
    return x;
  }
};

}  // namespace plans::sim
