#pragma once
// Whether a series of block averages is stationary, and from which block on.
//
// The start t0 of the production window is the one, among candidates in the first half of the series, that
// makes the error of the window's mean, s^2 g / (n - t0), smallest: the marginal standard error rule (MSER,
// White 1997) with g the statistical inefficiency of the blocks from t0 on, so that correlated blocks count
// as what they are worth. (Maximising the effective samples (n - t0) / g alone, as Chodera 2016 does, keeps a
// start-up that is over within a block or two: it raises the variance, not g.) The window is then judged
// against its own long-time error sigma^2 g / n: the blocks before t0 are a transient if their mean differs
// from the window's by more than z of that error. The window drifts if the slope of a straight line fitted to it
// exceeds z of its error, which comes from the fluctuations about the line and their own inefficiency. Slow
// fluctuations within a state raise that error, so they do not count as a drift; a steady trend does not, so it is
// found. A change beyond `evident` (20 %) counts whatever its error, since a smooth trend inflates the error
// estimate of its own series.
#include <cstddef>
#include <string>
#include <vector>

namespace ricochet {

/// Statistical inefficiency g >= 1 of x[0, n): 1 + 2 sum_t C(t), the normalised autocorrelations summed by
/// Geyer's initial monotone sequence estimator (Statistical Science 7, 473 (1992)).
double statisticalInefficiency(const double* x, std::size_t n);

struct StationarityOptions {
    double z = 4;             ///< a difference is significant beyond z standard errors
    double tolerance = 0.02;  ///< and only if it is also larger than this, relative to the window's mean
    /// A change larger than this, relative to the window's mean, is a drift or a start-up whatever its error:
    /// a trend raises the error estimate of its own series (its blocks look correlated, and few effective
    /// samples make Student's threshold large), so that a smooth decay by a factor of 8 over 100 blocks
    /// would otherwise pass as steady.
    double evident = 0.2;
    std::size_t minBlocks = 8;  ///< fewer blocks cannot be judged
};

struct Stationarity {
    bool judged = false;          ///< the series had enough blocks to be judged
    std::size_t blocks = 0;       ///< blocks in the series
    std::size_t start = 0;        ///< first block of the production window
    double mean = 0;              ///< mean over the window (unweighted block values)
    double inefficiency = 1;      ///< g of the window: blocks per independent sample
    double effectiveSamples = 0;  ///< (blocks - start) / g
    double transientShift = 0;    ///< (mean of blocks before start - window mean) / window mean
    bool transient = false;       ///< the blocks before start differ from the window beyond z errors and tolerance
    double drift = 0;             ///< the fitted line's change between the window's halves / window mean
    bool drifting = false;        ///< that change exceeds z errors and the tolerance
    /// Steady over the window; `includesTransient`: the average also covers blocks before it.
    bool steady(bool includesTransient) const { return judged && !drifting && !(includesTransient && transient); }
    /// The series falls: it drifts downwards, or starts above the rest (a cooling temperature).
    bool falls() const { return (drifting && drift < 0) || (transient && transientShift > 0); }
};

Stationarity judgeStationarity(const std::vector<double>& series, const StationarityOptions& options = {});

/// Several series of one run (e.g. temperature and pressure): the window starts at the latest of their
/// starts, and each is judged from there. `names` label the series in `describe`.
struct JointStationarity {
    std::vector<Stationarity> each;
    std::size_t start = 0;
    bool steady(bool includesTransient) const;
    /// Why the run is not steady, in words (empty when it is).
    std::string reason(const std::vector<std::string>& names, bool includesTransient) const;
};

JointStationarity judgeStationarity(const std::vector<std::vector<double>>& series,
                                    const StationarityOptions& options = {});

}  // namespace ricochet
