#include "ricochet/stationarity.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ricochet {

namespace {

double meanOf(const double* x, std::size_t n) {
    double s = 0;
    for (std::size_t k = 0; k < n; ++k) s += x[k];
    return n > 0 ? s / double(n) : 0.0;
}

double varianceOf(const double* x, std::size_t n, double mean) {
    double s = 0;
    for (std::size_t k = 0; k < n; ++k) s += (x[k] - mean) * (x[k] - mean);
    return n > 1 ? s / double(n - 1) : 0.0;
}

/// The z-standard-error threshold for a difference whose error comes from `dof` effective degrees of
/// freedom: Student's t quantile of the same tail, by its Cornish-Fisher expansion (Abramowitz & Stegun
/// 26.7.5), so that short series with few independent samples are not judged as if their error were exact.
double threshold(double z, double dof) {
    if (!(dof > 1)) dof = 1;
    const double z2 = z * z;
    return z + z * (z2 + 1) / (4 * dof) + z * (5 * z2 * z2 + 16 * z2 + 3) / (96 * dof * dof) +
           z * (3 * z2 * z2 * z2 + 19 * z2 * z2 + 17 * z2 - 15) / (384 * dof * dof * dof);
}

/// The candidate start whose window's mean has the smallest error, s^2 g / (n - t0): MSER (White, Simulation
/// 69, 323 (1997)) with the error of correlated samples. Candidates are spread over the first half so that
/// the cost stays O(n^2) whatever the length.
std::size_t detectStart(const std::vector<double>& x) {
    const std::size_t n = x.size();
    const std::size_t last = n / 2, stride = std::max<std::size_t>(1, last / 100);
    std::size_t best = 0;
    double bestError = INFINITY;
    for (std::size_t t0 = 0; t0 <= last; t0 += stride) {
        const std::size_t m = n - t0;
        const double mean = meanOf(x.data() + t0, m);
        const double error = varianceOf(x.data() + t0, m, mean) * statisticalInefficiency(x.data() + t0, m) / double(m);
        if (error < bestError) bestError = error, best = t0;
    }
    return best;
}

/// Judges x from block `start` on.
Stationarity judgeFrom(const std::vector<double>& x, std::size_t start, const StationarityOptions& options) {
    Stationarity s;
    s.blocks = x.size();
    s.start = start;
    const std::size_t n = x.size() - start;
    const double* w = x.data() + start;
    s.judged = x.size() >= options.minBlocks && n >= options.minBlocks / 2;
    if (n == 0) return s;
    s.mean = meanOf(w, n);
    s.inefficiency = statisticalInefficiency(w, n);
    s.effectiveSamples = double(n) / s.inefficiency;
    // Variance of one block, long-time: a mean over m blocks has the error sqrt(longVariance / m).
    const double longVariance = varianceOf(w, n, s.mean) * s.inefficiency;
    const double scale = std::abs(s.mean) > 0 ? std::abs(s.mean) : 1.0;
    if (start > 0) {
        // Judged against the larger of the window's inefficiency and that of the blocks before it: a window cut
        // just after a slow excursion underestimates its own, and the excursion would count as a start-up.
        const double before = statisticalInefficiency(x.data(), start);
        const double inflation = std::max(1.0, before / s.inefficiency);
        const double shift = meanOf(x.data(), start) - s.mean;
        const double error = std::sqrt(longVariance * inflation * (1.0 / double(start) + 1.0 / double(n)));
        s.transientShift = shift / scale;
        const double dof = double(n) / (s.inefficiency * inflation) - 1;
        s.transient =
            (std::abs(shift) > threshold(options.z, dof) * error && std::abs(shift) > options.tolerance * scale) ||
            std::abs(shift) > options.evident * scale;
    }
    if (n >= 4) {
        // The window's trend: a least-squares line whose slope is judged against the error that the
        // fluctuations about the line give it (their own statistical inefficiency), so a steady trend is not
        // hidden by the spread it causes itself.
        const double centre = 0.5 * double(n - 1);
        double sxx = 0, sxy = 0;
        for (std::size_t k = 0; k < n; ++k) {
            const double dk = double(k) - centre;
            sxx += dk * dk;
            sxy += dk * (w[k] - s.mean);
        }
        const double slope = sxy / sxx;
        std::vector<double> residual(n);
        double square = 0;
        for (std::size_t k = 0; k < n; ++k) {
            residual[k] = w[k] - s.mean - slope * (double(k) - centre);
            square += residual[k] * residual[k];
        }
        const double g = statisticalInefficiency(residual.data(), n);
        const double slopeError = std::sqrt(square / double(n - 2) * g / sxx);
        const double change = slope * 0.5 * double(n);  // the difference of the halves' means for a line
        s.drift = change / scale;
        s.drifting = (std::abs(slope) > threshold(options.z, double(n) / g - 2) * slopeError &&
                      std::abs(change) > options.tolerance * scale) ||
                     std::abs(change) > options.evident * scale;
    }
    return s;
}

}  // namespace

double statisticalInefficiency(const double* x, std::size_t n) {
    if (n < 2) return 1;
    const double mean = meanOf(x, n);
    double variance = 0;
    for (std::size_t k = 0; k < n; ++k) variance += (x[k] - mean) * (x[k] - mean);
    variance /= double(n);
    if (!(variance > 0)) return 1;
    auto autocorrelation = [&](std::size_t t) {
        double c = 0;
        for (std::size_t k = 0; k + t < n; ++k) c += (x[k] - mean) * (x[k + t] - mean);
        return c / (double(n) * variance);  // the biased estimator: its sequence is positive definite
    };
    // Geyer's initial monotone sequence: sums of neighbouring pairs C(2m) + C(2m+1) are positive and
    // decreasing for a stationary process; summing them until the first that is not is far less noisy
    // than stopping at the first non-positive C(t).
    double g = -1, previous = INFINITY;
    for (std::size_t m = 0; 2 * m + 1 < n; ++m) {
        const double pair = std::min(previous, autocorrelation(2 * m) + autocorrelation(2 * m + 1));
        if (pair <= 0) break;
        g += 2 * pair;
        previous = pair;
    }
    return std::max(1.0, g);
}

namespace {

/// Long series are judged on means of `factor` neighbouring blocks, so that the judgement's cost (quadratic
/// in the length where blocks are correlated) stays bounded however long the run: at most kJudgedBlocks.
constexpr std::size_t kJudgedBlocks = 1024;

std::size_t coarseningFactor(std::size_t blocks) { return (blocks + kJudgedBlocks - 1) / kJudgedBlocks; }

std::vector<double> coarsen(const std::vector<double>& x, std::size_t factor) {
    if (factor <= 1) return x;
    std::vector<double> out;
    for (std::size_t k = 0; k < x.size(); k += factor) {
        const std::size_t end = std::min(x.size(), k + factor);
        out.push_back(meanOf(x.data() + k, end - k));
    }
    return out;
}

/// A judgement of the coarsened series in units of the original blocks.
Stationarity inBlocks(Stationarity s, std::size_t factor, std::size_t blocks) {
    s.start = std::min(blocks, s.start * factor);
    s.blocks = blocks;
    return s;
}

}  // namespace

Stationarity judgeStationarity(const std::vector<double>& series, const StationarityOptions& options) {
    const std::size_t factor = coarseningFactor(series.size());
    const std::vector<double> x = coarsen(series, factor);
    return inBlocks(judgeFrom(x, x.size() >= options.minBlocks ? detectStart(x) : 0, options), factor, series.size());
}

bool JointStationarity::steady(bool includesTransient) const {
    for (const auto& s : each)
        if (!s.steady(includesTransient)) return false;
    return !each.empty();
}

std::string JointStationarity::reason(const std::vector<std::string>& names, bool includesTransient) const {
    char text[256];
    std::vector<std::string> transients, drifts;
    for (std::size_t k = 0; k < each.size(); ++k) {
        const Stationarity& s = each[k];
        const std::string name = k < names.size() ? names[k] : "series " + std::to_string(k);
        if (!s.judged) {
            std::snprintf(text, sizeof text, "only %zu averaging blocks, too few to judge stationarity",
                          s.blocks - (includesTransient ? 0 : s.start));
            return text;
        }
        if (includesTransient && s.transient) {
            std::snprintf(text, sizeof text, "%s %+.1f%%", name.c_str(), 100 * s.transientShift);
            transients.push_back(text);
        }
        if (s.drifting) {
            std::snprintf(text, sizeof text, "%s %+.1f%%", name.c_str(), 100 * s.drift);
            drifts.push_back(text);
        }
    }
    auto list = [](const std::vector<std::string>& items) {
        std::string out;
        for (std::size_t k = 0; k < items.size(); ++k) out += (k == 0 ? "" : ", ") + items[k];
        return out;
    };
    std::string out;
    if (!transients.empty()) {
        std::snprintf(text, sizeof text,
                      "the average includes a start-up transient (the first %zu of %zu blocks, off the rest by: ",
                      start, each.front().blocks);
        out = text + list(transients) + "); run with --equilibrate auto, or longer";
    }
    if (!drifts.empty())
        out += (out.empty() ? "" : "; ") + std::string("the averaged window drifts (change between its halves: ") +
               list(drifts) + ", beyond the long-time error)";
    return out;
}

JointStationarity judgeStationarity(const std::vector<std::vector<double>>& series,
                                    const StationarityOptions& options) {
    JointStationarity joint;
    std::size_t longest = 0;
    for (const auto& x : series) longest = std::max(longest, x.size());
    const std::size_t factor = coarseningFactor(longest);
    std::vector<std::vector<double>> coarse;
    for (const auto& x : series) coarse.push_back(coarsen(x, factor));
    std::size_t start = 0;
    for (const auto& x : coarse)
        if (x.size() >= options.minBlocks) start = std::max(start, detectStart(x));
    for (std::size_t k = 0; k < coarse.size(); ++k)
        joint.each.push_back(inBlocks(judgeFrom(coarse[k], start, options), factor, series[k].size()));
    joint.start = std::min(longest, start * factor);
    return joint;
}

}  // namespace ricochet
