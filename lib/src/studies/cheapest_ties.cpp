// SPDX-License-Identifier: BSD-3-Clause
// The statistics of the cheapest answer's confirmation: distribution-free confidence intervals of
// medians from order statistics, and the tie decision between contenders (docs/bench.md, "Ties").
// The timed runs themselves are the study's (work_precision.cpp).
#include <algorithm>
#include <cmath>
#include <numeric>

#include "ordo/core/errors.hpp"
#include "ordo/studies/work_precision.hpp"

namespace ordo {
namespace {

/// P(Bin(n, 1/2) = i), in log space (exact to round-off for any n of a benchmark).
double binomial_half_pmf(std::size_t n, std::size_t i) {
  const double nd = static_cast<double>(n), id = static_cast<double>(i);
  return std::exp(std::lgamma(nd + 1) - std::lgamma(id + 1) - std::lgamma(nd - id + 1) +
                  nd * std::log(0.5));
}

/// The largest rank l >= 1 with 2 P(Bin(n, 1/2) <= l - 1) <= 1 - level (0 when even
/// [x_(1), x_(n)] covers less than level), and *tail = P(Bin(n, 1/2) <= l - 1).
std::size_t lower_rank(std::size_t n, double level, double* tail = nullptr) {
  std::size_t l = 0;
  double below = 0;  // P(Bin <= l - 1)
  while (l + 1 <= (n + 1) / 2) {
    const double next = below + binomial_half_pmf(n, l);  // P(Bin <= l)
    if (2 * next > 1 - level) break;
    below = next;
    ++l;
  }
  if (tail) *tail = below;
  return l;
}

}  // namespace

void TieOptions::validate() const {
  if (max_rounds < 0 || max_rounds > 100000)
    throw OptionError("tie_rounds", "must be an integer in [0, 100000]");
  if (!(budget_s > 0) || !std::isfinite(budget_s)) throw OptionError("tie_budget", "must be > 0");
  if (!(level > 0 && level < 1)) throw OptionError("tie_level", "must be in (0, 1)");
  if (!(margin >= 0 && margin <= 1)) throw OptionError("tie_margin", "must be in [0, 1]");
  if (!(contender_factor >= 1) || !std::isfinite(contender_factor))
    throw OptionError("tie_contender_factor", "must be >= 1");
}

MedianInterval median_interval(std::vector<double> sample, double level) {
  MedianInterval m;
  m.runs = sample.size();
  m.median = median(sample);
  const std::size_t n = sample.size();
  double tail = 0;
  const std::size_t l = lower_rank(n, level, &tail);
  if (l == 0) return m;
  std::sort(sample.begin(), sample.end());
  m.lo = sample[l - 1];
  m.hi = sample[n - l];
  m.coverage = 1 - 2 * tail;
  return m;
}

std::size_t min_sample_for_interval(double level) {
  std::size_t n = 1;
  while (lower_rank(n, level) == 0 && n < 1000000) ++n;
  return n;
}

TieDecision decide_tie(const std::vector<std::vector<double>>& samples, double level,
                       double margin) {
  TieDecision d;
  for (const auto& s : samples) d.intervals.push_back(median_interval(s, level));
  std::vector<std::size_t> by_median(samples.size());
  std::iota(by_median.begin(), by_median.end(), std::size_t{0});
  std::stable_sort(by_median.begin(), by_median.end(), [&](std::size_t a, std::size_t b) {
    return d.intervals[a].median < d.intervals[b].median;
  });
  if (by_median.empty()) return d;
  const MedianInterval& best = d.intervals[by_median.front()];
  const auto separated = [&](std::size_t j) {
    const MedianInterval& other = d.intervals[j];
    return best.valid() && other.valid() && best.hi * (1 + margin) < other.lo;
  };
  d.order.push_back(by_median.front());
  for (std::size_t k = 1; k < by_median.size(); ++k)
    if (!separated(by_median[k])) d.order.push_back(by_median[k]);
  d.tied = d.order.size();
  for (std::size_t k = 1; k < by_median.size(); ++k)
    if (separated(by_median[k])) d.order.push_back(by_median[k]);
  return d;
}

std::string_view to_string(TieStop stop) {
  switch (stop) {
    case TieStop::not_needed:
      return "not needed";
    case TieStop::separated:
      return "separated";
    case TieStop::rounds:
      return "round budget spent";
    case TieStop::time:
      return "time budget spent";
  }
  return "not needed";
}

}  // namespace ordo
