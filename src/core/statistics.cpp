#include "core/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tubule {
namespace {

constexpr double kEps = 1e-15;
constexpr double kTiny = 1e-300;
constexpr int kMaxIterations = 10000;

// Continued fraction of the upper incomplete gamma, Q(a, x) for x >= a + 1 (modified Lentz).
double gamma_q_fraction(double a, double x) {
  double b = x + 1.0 - a, c = 1.0 / kTiny, d = 1.0 / b, h = d;
  for (int i = 1; i < kMaxIterations; ++i) {
    double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < kEps) break;
  }
  return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}

// Continued fraction of the incomplete beta (A&S 26.5.8), modified Lentz.
double beta_fraction(double a, double b, double x) {
  double qab = a + b, qap = a + 1.0, qam = a - 1.0;
  double c = 1.0, d = 1.0 - qab * x / qap;
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m < kMaxIterations; ++m) {
    int m2 = 2 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < kEps) break;
  }
  return h;
}

// The x in [lo, hi] where the increasing function f reaches p, by bisection to relative precision.
template <class F>
double invert_increasing(F f, double p, double lo, double hi) {
  while (f(hi) < p) hi *= 2.0;  // grow the bracket (the distributions have infinite support)
  for (int i = 0; i < 200 && hi - lo > 1e-12 * std::max(1.0, std::abs(hi)); ++i) {
    double mid = 0.5 * (lo + hi);
    (f(mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

double regularized_gamma_p(double a, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= a + 1.0) return 1.0 - gamma_q_fraction(a, x);
  // Series: P = x^a e^-x / Gamma(a + 1) * sum x^n / ((a + 1) ... (a + n)).
  double term = 1.0 / a, sum = term;
  for (int n = 1; n < kMaxIterations; ++n) {
    term *= x / (a + n);
    sum += term;
    if (std::abs(term) < std::abs(sum) * kEps) break;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

double regularized_beta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x));
  // The fraction converges fast for x < (a + 1) / (a + b + 2); use the symmetry otherwise.
  if (x < (a + 1.0) / (a + b + 2.0)) return front * beta_fraction(a, b, x) / a;
  return 1.0 - front * beta_fraction(b, a, 1.0 - x) / b;
}

double chi_square_quantile(double p, double dof) {
  return invert_increasing([&](double x) { return regularized_gamma_p(0.5 * dof, 0.5 * x); }, p, 0.0,
                           std::max(1.0, 2.0 * dof));
}

double student_t_quantile(double p, double dof) {
  if (p == 0.5) return 0.0;
  // For t >= 0, P(T <= t) = 1 - I_{dof / (dof + t^2)}(dof / 2, 1 / 2) / 2.
  auto cdf_upper = [&](double t) { return 1.0 - 0.5 * regularized_beta(0.5 * dof, 0.5, dof / (dof + t * t)); };
  double q = p > 0.5 ? p : 1.0 - p;
  double t = invert_increasing(cdf_upper, q, 0.0, 4.0);
  return p > 0.5 ? t : -t;
}

Interval poisson_rate_interval(std::int64_t events, double exposure, double confidence) {
  double alpha = 1.0 - confidence;
  double k = static_cast<double>(events);
  double low = events > 0 ? 0.5 * chi_square_quantile(0.5 * alpha, 2.0 * k) : 0.0;
  double high = 0.5 * chi_square_quantile(1.0 - 0.5 * alpha, 2.0 * k + 2.0);
  return {low / exposure, high / exposure};
}

Interval exponential_mean_interval(std::int64_t count, double total, double confidence) {
  double alpha = 1.0 - confidence, n2 = 2.0 * static_cast<double>(count);
  return {2.0 * total / chi_square_quantile(1.0 - 0.5 * alpha, n2), 2.0 * total / chi_square_quantile(0.5 * alpha, n2)};
}

}  // namespace tubule
