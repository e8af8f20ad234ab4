#pragma once
// The Wilson score interval for a success rate: unlike the normal
// approximation it stays inside [0, 1] and is not empty at 0/n or n/n, which
// matters with the paper's 20 rollouts a cell.
namespace seedumi {

struct RateInterval {
  double low = 0.0;
  double high = 1.0;
};

// z of a two-sided 95 % interval.
inline constexpr double kWilsonZ95 = 1.959963984540054;

// successes out of trials; 0 trials gives [0, 1] (nothing known). ConfigError
// for negative counts or successes > trials.
RateInterval wilson_interval(int successes, int trials, double z = kWilsonZ95);

}  // namespace seedumi
