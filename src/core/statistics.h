// Confidence intervals for the rates `tubule fit` estimates: exact Poisson intervals for event counts
// over an exposure time (Garwood 1936, Biometrika 28:437), exact intervals for the mean of exponential
// durations (chi-square, Epstein & Sobel 1953), and Student's t for means of event slopes. The special
// functions are the regularized incomplete gamma and beta functions, evaluated by their series and
// continued fractions (Abramowitz & Stegun 6.5.29, 26.5.8; modified Lentz evaluation), inverted by
// bisection: slow by numerical-library standards, exact to ~1e-10, and far below a millisecond a call.
#pragma once

#include <cstdint>

namespace tubule {

// P(a, x) = gamma(a, x) / Gamma(a), a > 0, x >= 0.
double regularized_gamma_p(double a, double x);
// I_x(a, b), a, b > 0, x in [0, 1].
double regularized_beta(double a, double b, double x);

// The p-quantile of the chi-square distribution with `dof` > 0 degrees of freedom, p in (0, 1).
double chi_square_quantile(double p, double dof);
// The p-quantile of Student's t with `dof` > 0 degrees of freedom, p in (0, 1).
double student_t_quantile(double p, double dof);

struct Interval {
  double low = 0.0;
  double high = 0.0;
};

// The exact (central, two-sided) `confidence` interval of a Poisson rate with `events` seen over
// `exposure` (> 0): [chi2(a/2; 2k) / 2T, chi2(1 - a/2; 2k + 2) / 2T], with the lower bound 0 for k = 0.
Interval poisson_rate_interval(std::int64_t events, double exposure, double confidence = 0.95);

// The exact interval of the mean of exponential durations, `count` (> 0) complete ones summing to
// `total` (with censored ones, `total` includes their time: the interval is then approximate).
Interval exponential_mean_interval(std::int64_t count, double total, double confidence = 0.95);

}  // namespace tubule
