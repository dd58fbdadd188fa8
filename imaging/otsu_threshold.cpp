#include "avatar/imaging/otsu_threshold.h"

#include <algorithm>
#include <stdexcept>

namespace avatar {

TwoPhaseThreshold otsuThreshold(const std::vector<float>& values, int bins) {
  if (values.empty()) throw std::invalid_argument("Otsu threshold: the image is empty");
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  const double vmin = *lo, vmax = *hi;
  if (!(vmax > vmin))
    throw std::invalid_argument("Otsu threshold: the image is constant (no grains to separate)");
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
  // Modes on a finer histogram, smoothed over 5 bins (noise), one per class.
  const int fine = 1024;
  const double fw = (vmax - vmin) / fine;
  std::vector<double> h(std::size_t(fine), 0.0);
  for (float v : values) h[std::size_t(std::min(fine - 1, int((v - vmin) / fw)))] += 1.0;
  std::vector<double> sm(h.size(), 0.0);
  for (int b = 0; b < fine; ++b)
    for (int d = -2; d <= 2; ++d)
      sm[std::size_t(b)] += h[std::size_t(std::clamp(b + d, 0, fine - 1))];
  const int split = std::clamp(int((out.threshold - vmin) / fw), 1, fine - 1);
  auto modeIn = [&](int from, int to) {
    int peak = from;
    for (int b = from; b < to; ++b)
      if (sm[std::size_t(b)] > sm[std::size_t(peak)]) peak = b;
    double offset = 0.0;
    if (peak > 0 && peak + 1 < fine) {
      const double l = sm[std::size_t(peak - 1)], c = sm[std::size_t(peak)],
                   r = sm[std::size_t(peak + 1)];
      if (l - 2 * c + r < 0.0) offset = 0.5 * (l - r) / (l - 2 * c + r);
    }
    return float(vmin + (peak + 0.5 + offset) * fw);
  };
  out.darkMode = modeIn(0, split);
  out.brightMode = modeIn(split, fine);
  return out;
}

}  // namespace avatar
