// The histogram helper of the distribution outputs (plugins/output/histogram.hpp): binning, references,
// chi^2, the deferred unit of ScaledSampler.
#include "../../plugins/output/histogram.hpp"

#include <boost/test/unit_test.hpp>
#include <random>

using namespace ricochet;

BOOST_AUTO_TEST_SUITE(histogram)

BOOST_AUTO_TEST_CASE(bins_edges_and_out_of_range) {
    dist::Histogram h(-1, 1, 4);
    for (double x : {-1.0, -0.75, -0.5, 0.0, 0.49, 0.5, 0.999, 1.0, 2.0, -1.5, double(NAN)}) h.add(x);
    BOOST_TEST(h.count(0) == 2);  // -1, -0.75
    BOOST_TEST(h.count(1) == 1);  // -0.5
    BOOST_TEST(h.count(2) == 2);  // 0, 0.49
    BOOST_TEST(h.count(3) == 2);  // 0.5, 0.999
    BOOST_TEST(h.overflow() == 2);
    BOOST_TEST(h.underflow() == 2);  // -1.5 and NaN
    BOOST_TEST(h.total() == 11);
    BOOST_TEST(h.width() == 0.5);
}

BOOST_AUTO_TEST_CASE(reference_cdfs) {
    BOOST_TEST(dist::reference::gaussian(0) == 0.5);
    BOOST_TEST(std::abs(dist::reference::gaussian(1.959963984540054) - 0.975) < 1e-12);
    BOOST_TEST(dist::reference::isotropicContact(-1) == 0);
    BOOST_TEST(dist::reference::isotropicContact(0) == 1);
    BOOST_TEST(std::abs(dist::reference::isotropicContact(-0.5) - 0.75) < 1e-15);
    BOOST_TEST(std::abs(dist::reference::exponential(1) - (1 - std::exp(-1.0))) < 1e-15);
    // Gamma(n): P(1, x) is the exponential; P(2, x) = 1 - e^-x (1 + x); P(n, n) -> 1/2 for large n.
    BOOST_TEST(std::abs(dist::reference::gamma(1)(0.7) - dist::reference::exponential(0.7)) < 1e-15);
    BOOST_TEST(std::abs(dist::reference::gamma(2)(1.5) - (1 - std::exp(-1.5) * 2.5)) < 1e-15);
    BOOST_TEST(std::abs(dist::reference::gamma(100)(100) - 0.5) < 0.03);
}

BOOST_AUTO_TEST_CASE(gaussian_sample_passes_and_shifted_sample_fails) {
    std::mt19937_64 rng(7);
    std::normal_distribution<double> normal(0, 1);
    dist::Histogram good(-5, 5, 50), shifted(-5, 5, 50);
    for (int k = 0; k < 200000; ++k) {
        const double x = normal(rng);
        good.add(x);
        shifted.add(1.02 * x);  // a 2 % wider Gaussian must be detected
    }
    const auto a = dist::tabulate("v", good, dist::reference::gaussian);
    const auto b = dist::tabulate("v", shifted, dist::reference::gaussian);
    BOOST_TEST_MESSAGE("chi2/dof " << a.chi2 / a.dof << " (Gaussian), " << b.chi2 / b.dof << " (2 % wider)");
    BOOST_TEST(a.dof > 30);
    BOOST_TEST(a.chi2 / a.dof < 1.5);
    BOOST_TEST(b.chi2 / b.dof > 3);
    // Normalised density: sum p dx = fraction inside the range.
    double sum = 0;
    for (const auto& row : a.rows) sum += row[1] * 0.2;
    BOOST_TEST(std::abs(sum - (1 - good.overflow() / good.total() - good.underflow() / good.total())) < 1e-12);
    BOOST_TEST(a.rows.size() == 50);
    BOOST_TEST(a.columns.size() == a.rows[0].size());
}

BOOST_AUTO_TEST_CASE(scaled_sampler_reports_in_units_of_the_mean) {
    std::mt19937_64 rng(11);
    std::exponential_distribution<double> expo(1.0 / 3.7);  // mean 3.7
    dist::ScaledSampler s(8, 40, 0.5, 25, 500);
    for (int k = 0; k < 100000; ++k) s.add(expo(rng));
    s.finish();
    BOOST_TEST(std::abs(s.mean() - 3.7) / 3.7 < 0.02);
    const auto t = s.coarse("x", dist::reference::exponential);
    BOOST_TEST(t.chi2 / t.dof < 1.6);
    // The range is 8 provisional units = 8 (provisional mean / mean) in the reported unit: close to 8.
    const double top = t.rows.back()[0] + 0.5 * (t.rows[1][0] - t.rows[0][0]);
    BOOST_TEST(std::abs(top - 8) < 0.8);
    const auto f = s.fine("x_small", dist::reference::exponential);
    BOOST_TEST(f.chi2 / f.dof < 1.6);
    // An explicit unit: in units of half the mean, the histogram is exp(-x/2)/2, not exp(-x).
    const auto wrong = s.coarse("x", dist::reference::exponential, 0.5 * s.mean());
    BOOST_TEST(wrong.chi2 / wrong.dof > 10);
}

BOOST_AUTO_TEST_CASE(scaled_sampler_waits_for_an_explicit_unit_and_handles_zeros) {
    dist::ScaledSampler s(10, 10, 1, 10, 0);
    for (int k = 0; k < 1000; ++k) s.add(2.0);
    BOOST_TEST(!s.settled());
    BOOST_TEST(s.bufferMean() == 2.0);
    s.settle(4.0);
    BOOST_TEST(s.settled());
    const auto t = s.coarse("x", dist::reference::exponential);  // all values at x = 1
    double n = 0;
    for (const auto& row : t.rows) n += row[4];
    BOOST_TEST(n == 1000);
    dist::ScaledSampler zeros(10, 10, 1, 10, 100);
    for (int k = 0; k < 250; ++k) zeros.add(0.0);
    zeros.finish();
    BOOST_TEST(zeros.degenerate());
    BOOST_TEST(zeros.count() == 250);
}

BOOST_AUTO_TEST_SUITE_END()
