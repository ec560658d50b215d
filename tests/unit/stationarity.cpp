// Stationarity judgement: a start-up is found and left out, a stationary series (even one with slow
// fluctuations of several per cent) is steady, a drift is found, and too short a series is not judged.
#include "ricochet/stationarity.hpp"

#include <boost/test/unit_test.hpp>

#include <chrono>
#include <cmath>
#include <random>
#include <vector>

using namespace ricochet;

namespace {

/// AR(1) noise around `mean`: relative amplitude `sigma`, correlation `rho` between neighbouring blocks.
std::vector<double> correlated(std::size_t n, double mean, double sigma, double rho, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> normal;
    std::vector<double> x;
    double e = sigma * normal(rng);
    for (std::size_t k = 0; k < n; ++k) {
        x.push_back(mean * (1 + e));
        e = rho * e + std::sqrt(1 - rho * rho) * sigma * normal(rng);
    }
    return x;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(stationarity)

BOOST_AUTO_TEST_CASE(independent_samples_have_inefficiency_near_one) {
    const auto x = correlated(4000, 1, 0.01, 0, 1);
    const double g = statisticalInefficiency(x.data(), x.size());
    BOOST_TEST(g >= 1);
    BOOST_TEST(g < 1.3);
}

BOOST_AUTO_TEST_CASE(correlated_samples_have_the_textbook_inefficiency) {
    // AR(1): g = (1 + rho) / (1 - rho) = 9 for rho = 0.8.
    const auto x = correlated(20000, 1, 0.01, 0.8, 2);
    const double g = statisticalInefficiency(x.data(), x.size());
    BOOST_TEST(g > 7);
    BOOST_TEST(g < 11);
}

BOOST_AUTO_TEST_CASE(a_decaying_start_up_is_detected_and_left_out) {
    // T relaxes from 4x its steady value with a time constant of 3 blocks, as a run from a lattice does.
    auto x = correlated(60, 0.1, 0.01, 0.3, 3);
    for (std::size_t k = 0; k < x.size(); ++k) x[k] += 0.3 * std::exp(-double(k) / 3);
    const Stationarity s = judgeStationarity(x);
    BOOST_TEST(s.judged);
    BOOST_TEST(s.start >= 6u);
    BOOST_TEST(s.start <= 30u);
    BOOST_TEST(s.transient);
    BOOST_TEST(!s.steady(true));  // averaging everything includes the start-up
    BOOST_TEST(s.steady(false));  // the window after it is steady
    BOOST_TEST(std::abs(s.mean / 0.1 - 1) < 0.02);
}

BOOST_AUTO_TEST_CASE(stationary_series_are_steady_over_many_seeds) {
    int unsteady = 0;
    for (std::uint64_t seed = 10; seed < 110; ++seed) {
        const auto x = correlated(30, 1, 0.01, 0.5, seed);
        if (!judgeStationarity(x).steady(true)) ++unsteady;
    }
    BOOST_TEST(unsteady <= 2);
}

BOOST_AUTO_TEST_CASE(slow_fluctuations_of_a_few_per_cent_are_not_a_drift) {
    // +-3-4 % between windows, correlated over ~20 blocks: a state with slow fluctuations (as the study's dense,
    // strongly inelastic cell), not a drift.
    int unsteady = 0;
    for (std::uint64_t seed = 200; seed < 300; ++seed) {
        const auto x = correlated(280, 1, 0.035, 0.95, seed);
        if (!judgeStationarity(x).steady(true)) ++unsteady;
    }
    BOOST_TEST(unsteady <= 5);
}

BOOST_AUTO_TEST_CASE(a_drift_is_found) {
    // Heating without end (elastic spheres under shear): +50 % over the run.
    auto x = correlated(40, 1, 0.01, 0.3, 4);
    for (std::size_t k = 0; k < x.size(); ++k) x[k] *= 1 + 0.5 * double(k) / 40;
    const Stationarity s = judgeStationarity(x);
    BOOST_TEST(s.drifting);
    BOOST_TEST(s.drift > 0.05);
    BOOST_TEST(!s.steady(false));
}

BOOST_AUTO_TEST_CASE(a_smooth_decay_is_not_steady_however_correlated_it_looks) {
    // A cooling gas: T falls by a factor of 8 over the run, with 1 % noise. The trend makes the blocks look
    // correlated and its own significance small; the size of the change decides.
    for (std::size_t n : {10, 40, 100}) {
        BOOST_TEST_CONTEXT(n << " blocks") {
            auto x = correlated(n, 1, 0.01, 0, 6);
            for (std::size_t k = 0; k < n; ++k) x[k] *= std::exp(-std::log(8.0) * double(k) / double(n - 1));
            const Stationarity s = judgeStationarity(x);
            BOOST_TEST(s.drifting);
            BOOST_TEST(s.drift < -0.2);
            BOOST_TEST(!s.steady(false));
            StationarityOptions lenient;
            lenient.evident = 1e9;  // significance alone
            BOOST_TEST(judgeStationarity(x, lenient).steady(false));
        }
    }
}

BOOST_AUTO_TEST_CASE(a_significant_but_tiny_change_is_within_tolerance) {
    auto x = correlated(400, 1, 1e-4, 0, 5);
    for (std::size_t k = 200; k < x.size(); ++k) x[k] *= 1.005;  // 0.5 %, many sigma
    const Stationarity s = judgeStationarity(x);
    BOOST_TEST(!s.drifting);
    StationarityOptions strict;
    strict.tolerance = 0.001;
    BOOST_TEST(!judgeStationarity(x, strict).steady(true));
}

BOOST_AUTO_TEST_CASE(constant_series_are_steady) {
    const std::vector<double> x(20, 2.5);
    const Stationarity s = judgeStationarity(x);
    BOOST_TEST(s.steady(true));
    BOOST_TEST(s.inefficiency == 1);
}

BOOST_AUTO_TEST_CASE(too_short_a_series_is_not_judged) {
    const auto x = correlated(5, 1, 0.01, 0, 6);
    const Stationarity s = judgeStationarity(x);
    BOOST_TEST(!s.judged);
    BOOST_TEST(!s.steady(true));
    const JointStationarity joint = judgeStationarity(std::vector<std::vector<double>>{x});
    BOOST_TEST(joint.reason({"temperature"}, true).find("too few") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(joint_window_starts_at_the_latest_start) {
    auto a = correlated(60, 1, 0.01, 0.3, 7), b = correlated(60, 1, 0.01, 0.3, 8);
    for (std::size_t k = 0; k < 60; ++k) b[k] += 2 * std::exp(-double(k) / 4);
    const JointStationarity joint = judgeStationarity(std::vector<std::vector<double>>{a, b});
    BOOST_TEST(joint.start >= 8u);
    BOOST_TEST(joint.each[0].start == joint.start);
    BOOST_TEST(!joint.steady(true));
    BOOST_TEST(joint.steady(false));
    BOOST_TEST(joint.reason({"temperature", "pressure"}, true).find("pressure") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(long_series_are_judged_in_bounded_time_with_the_same_answer) {
    // 100 000 correlated blocks (a run of 10^9 collisions at N = 2000) with a start-up in the first 2 %:
    // judged on means of neighbouring blocks, the start and the verdict are those of the fine series.
    auto x = correlated(100000, 1, 0.01, 0.9, 9);
    for (std::size_t k = 0; k < x.size(); ++k) x[k] += 0.5 * std::exp(-double(k) / 400);
    const auto begin = std::chrono::steady_clock::now();
    const Stationarity s = judgeStationarity(x);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    BOOST_TEST(seconds < 5);
    BOOST_TEST(s.blocks == 100000u);
    BOOST_TEST(s.start >= 1000u);
    BOOST_TEST(s.start <= 10000u);
    BOOST_TEST(s.transient);
    BOOST_TEST(s.steady(false));
    const JointStationarity joint = judgeStationarity(std::vector<std::vector<double>>{x, x});
    BOOST_TEST(joint.start == s.start);
}

BOOST_AUTO_TEST_SUITE_END()
