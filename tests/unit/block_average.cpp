// Block averaging: exact values from totals, the textbook standard error where only one level counts, an
// error close to sigma/sqrt(n) for independent samples and a larger, correct one for correlated samples.
#include "ricochet/block_average.hpp"

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <random>
#include <vector>

using ricochet::BlockAverage;

namespace {

/// Mean of x as the ratio of the sums (sum x, count).
std::vector<double> meanOf(const std::vector<double>& s) { return {s[1] > 0 ? s[0] / s[1] : NAN}; }

struct Outcome {
    double estimate, naive, value;
};

/// Feeds samples `perBlock` at a time; returns the blocking error and the naive sigma/sqrt(n).
Outcome analyse(const std::vector<double>& x, std::size_t perBlock) {
    BlockAverage b(2);
    double sum = 0, square = 0;
    for (std::size_t k = 0; k < x.size(); ++k) {
        b[0] += x[k];
        b[1] += 1;
        sum += x[k];
        square += x[k] * x[k];
        if ((k + 1) % perBlock == 0) b.closeBlock();
    }
    const double n = double(x.size()), mean = sum / n;
    const double variance = (square - n * mean * mean) / (n - 1);
    const auto e = b.estimate(meanOf);
    return {e.error[0], std::sqrt(variance / n), e.value[0]};
}

std::vector<double> iid(std::size_t n, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> g(3.0, 2.0);
    std::vector<double> x(n);
    for (auto& v : x) v = g(rng);
    return x;
}

std::vector<double> ar1(std::size_t n, double phi, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> g(0.0, 1.0);
    std::vector<double> x(n);
    double v = g(rng);
    const double scale = std::sqrt(1 - phi * phi);
    for (auto& out : x) out = v = phi * v + scale * g(rng);
    return x;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(block_average)

BOOST_AUTO_TEST_CASE(values_come_from_the_totals_not_from_block_means) {
    BlockAverage b(2);
    b[0] = 1, b[1] = 1;
    b.closeBlock();
    b[0] = 10, b[1] = 2;
    b.closeBlock();
    b[0] = 4, b[1] = 1;  // still open: counts in the value
    const auto e = b.estimate(meanOf);
    BOOST_TEST(e.value[0] == 15.0 / 4.0);
    BOOST_TEST(std::isnan(e.error[0]));  // fewer than 4 closed blocks
    BOOST_TEST(b.blocks() == 2u);
    const auto t = b.totals();
    BOOST_TEST(t[0] == 15.0);
    BOOST_TEST(t[1] == 4.0);
    b.clear();
    BOOST_TEST(b.blocks() == 0u);
    BOOST_TEST(b.totals()[0] == 0.0);
    BOOST_TEST(std::isnan(b.estimate(meanOf).value[0]));
}

BOOST_AUTO_TEST_CASE(few_blocks_give_the_textbook_standard_error) {
    BlockAverage b(2);
    for (int k = 1; k <= 3; ++k) {
        b[0] = k, b[1] = 1;
        b.closeBlock();
    }
    BOOST_TEST(std::isnan(b.estimate(meanOf).error[0]));
    // 10 blocks of values 1..10: only level 0 counts (level 1 would have 5 < 16 blocks).
    b.clear();
    for (int k = 1; k <= 10; ++k) {
        b[0] = 2.0 * k, b[1] = 2;
        b.closeBlock();
    }
    const auto e = b.estimate(meanOf);
    BOOST_TEST(e.value[0] == 5.5);
    BOOST_TEST(e.error[0] == std::sqrt(82.5 / 90.0), boost::test_tools::tolerance(1e-12));
    // Four blocks: the minimum for an error.
    b.clear();
    for (double v : {1.0, 2.0, 3.0, 6.0}) {
        b[0] = v, b[1] = 1;
        b.closeBlock();
    }
    BOOST_TEST(b.estimate(meanOf).error[0] == std::sqrt(14.0 / 12.0), boost::test_tools::tolerance(1e-12));
    // Constant data: no error at all.
    b.clear();
    for (int k = 0; k < 64; ++k) {
        b[0] = 0.75, b[1] = 1;
        b.closeBlock();
    }
    BOOST_TEST(b.estimate(meanOf).error[0] == 0.0, boost::test_tools::tolerance(1e-15));
}

BOOST_AUTO_TEST_CASE(resize_starts_over) {
    BlockAverage b(1);
    b[0] = 5;
    b.closeBlock();
    b.resize(3);
    BOOST_TEST(b.blocks() == 0u);
    BOOST_TEST(b.totals().size() == 3u);
    BOOST_TEST(b.totals()[2] == 0.0);
}

BOOST_AUTO_TEST_CASE(independent_samples_error_is_sigma_over_root_n) {
    double ratioSum = 0;
    const int trials = 12;
    for (int trial = 0; trial < trials; ++trial) {
        const auto x = iid(1 << 14, 100 + trial);
        const Outcome o = analyse(x, 4);  // 4096 blocks
        const double ratio = o.estimate / o.naive;
        BOOST_TEST_MESSAGE("iid trial " << trial << ": blocking / naive = " << ratio);
        // Each trial: the maximum over levels is biased upward a little, and the coarsest levels are noisy.
        BOOST_TEST(ratio > 0.8);
        BOOST_TEST(ratio < 1.6);
        BOOST_TEST(std::abs(o.value - 3.0) < 5 * o.naive);
        ratioSum += ratio;
    }
    const double mean = ratioSum / trials;
    BOOST_TEST_MESSAGE("iid mean ratio " << mean);
    BOOST_TEST(mean > 0.95);
    BOOST_TEST(mean < 1.35);
}

BOOST_AUTO_TEST_CASE(correlated_samples_error_exceeds_the_naive_one) {
    // AR(1) with phi: the true error of the mean is naive * sqrt((1 + phi) / (1 - phi)).
    for (double phi : {0.9, 0.97}) {
        const double factor = std::sqrt((1 + phi) / (1 - phi));
        double ratioSum = 0;
        const int trials = 6;
        for (int trial = 0; trial < trials; ++trial) {
            const auto x = ar1(1 << 17, phi, 500 + trial);
            const Outcome o = analyse(x, 16);  // 8192 blocks
            const double ratio = o.estimate / o.naive;
            BOOST_TEST_MESSAGE("AR(1) phi " << phi << " trial " << trial << ": blocking / naive = " << ratio
                                            << " (exact " << factor << ")");
            BOOST_TEST(ratio > 0.5 * factor);
            BOOST_TEST(ratio < 1.6 * factor);
            ratioSum += ratio;
        }
        BOOST_TEST(ratioSum / trials > 0.75 * factor);
        BOOST_TEST(ratioSum / trials < 1.3 * factor);
    }
}

BOOST_AUTO_TEST_CASE(odd_block_counts_and_several_quantities) {
    // Two quantities at once (mean of x and of 2x + 1), an odd number of blocks at every level.
    auto derive = [](const std::vector<double>& s) {
        return std::vector<double>{s[0] / s[1], (2 * s[0] + s[1]) / s[1]};
    };
    BlockAverage b(2);
    const auto x = iid(999, 7);
    for (double v : x) {
        b[0] += v;
        b[1] += 1;
        b.closeBlock();
    }
    const auto e = b.estimate(derive);
    BOOST_REQUIRE_EQUAL(e.value.size(), 2u);
    BOOST_TEST(e.value[1] == 2 * e.value[0] + 1, boost::test_tools::tolerance(1e-12));
    BOOST_TEST(e.error[1] == 2 * e.error[0], boost::test_tools::tolerance(1e-9));
    BOOST_TEST(e.error[0] > 0.04);  // sigma = 2, n = 999: 0.063
    BOOST_TEST(e.error[0] < 0.10);
}

BOOST_AUTO_TEST_SUITE_END()
