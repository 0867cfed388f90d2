#include "zeus/calibration/acfr_estimate.hpp"

#include <cmath>
#include <stdexcept>

namespace zeus::calibration {
namespace {

constexpr double kZScoreLimit = 2.0;

struct Moments {
  double mean = 0;
  double deviation = 0;  // population (divides by n), as scipy.stats.zscore
};

Moments moments(const std::vector<double>& values) {
  Moments m;
  for (double v : values) m.mean += v / static_cast<double>(values.size());
  double sum = 0;
  for (double v : values) sum += (v - m.mean) * (v - m.mean);
  m.deviation = std::sqrt(sum / static_cast<double>(values.size()));
  return m;
}

bool within(double value, const Moments& m) {
  return m.deviation == 0.0 || std::abs(value - m.mean) / m.deviation < kZScoreLimit;
}

}  // namespace

AcfrEstimate acfr_estimate(const std::vector<AcfrRow>& rows) {
  if (rows.empty()) throw std::invalid_argument("acfr_estimate: no rows");
  AcfrEstimate out;
  out.rows = rows.size();
  for (const auto& row : rows)
    for (int p = 0; p < 6; ++p)
      out.plain_mean(p) += row[static_cast<std::size_t>(p)] / static_cast<double>(rows.size());

  std::vector<AcfrRow> kept = rows;
  for (std::size_t p = 0; p < 6; ++p) {
    std::vector<double> column;
    for (const auto& row : kept) column.push_back(row[p]);
    const Moments m = moments(column);
    std::vector<AcfrRow> next;
    for (const auto& row : kept)
      if (within(row[p], m)) next.push_back(row);
    kept = std::move(next);
  }
  // A filter cannot empty the set: the value nearest the mean always has |z| < 1.
  out.kept_rows = kept.size();

  for (std::size_t p = 0; p < 6; ++p) {
    std::vector<double> column;
    for (const auto& row : kept) column.push_back(row[p]);
    const Moments m = moments(column);
    std::vector<double> values;
    for (double v : column)
      if (within(v, m)) values.push_back(v);
    const Moments final = moments(values);
    const auto i = static_cast<Eigen::Index>(p);
    out.value(i) = final.mean;
    const double n = static_cast<double>(values.size());
    out.spread(i) = values.size() > 1 ? final.deviation * std::sqrt(n / (n - 1.0)) : 0.0;
  }
  return out;
}

}  // namespace zeus::calibration
