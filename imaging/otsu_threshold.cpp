#include "avatar/imaging/otsu_threshold.h"

#include <algorithm>
#include <stdexcept>

namespace avatar {

TwoPhaseThreshold otsuThreshold(const std::vector<float>& values, int bins) {
  if (values.empty()) throw std::invalid_argument("Otsu threshold: the image is empty");
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  const double vmin = *lo, vmax = *hi;
  if (!(vmax > vmin)) throw std::invalid_argument("Otsu threshold: the image is constant (no grains to separate)");
  const double width = (vmax - vmin) / bins;
  std::vector<double> count(std::size_t(bins), 0.0), sum(std::size_t(bins), 0.0);
  for (float v : values) {
    const int b = std::min(bins - 1, int((v - vmin) / width));
    count[std::size_t(b)] += 1.0;
    sum[std::size_t(b)] += v;
  }
  const double total = double(values.size());
  double totalSum = 0.0;
  for (double s : sum) totalSum += s;
  double w0 = 0.0, s0 = 0.0, best = -1.0;
  TwoPhaseThreshold out;
  for (int b = 0; b < bins - 1; ++b) {
    w0 += count[std::size_t(b)];
    s0 += sum[std::size_t(b)];
    const double w1 = total - w0;
    if (w0 <= 0.0 || w1 <= 0.0) continue;
    const double m0 = s0 / w0, m1 = (totalSum - s0) / w1;
    const double between = w0 * w1 * (m0 - m1) * (m0 - m1);
    if (between > best) {
      best = between;
      out.threshold = float(vmin + (b + 1) * width);
      out.darkMean = float(m0);
      out.brightMean = float(m1);
    }
  }
  return out;
}

}  // namespace avatar
