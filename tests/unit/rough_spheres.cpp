// RoughHardSphere: one collision loses exactly the closed-form energy (mu/2)(1 - alpha^2)(n.g)^2 +
// (mu_t/2)(1 - beta^2)|g_t|^2 and keeps the momentum and the angular momentum about the contact point; beta =
// -1 is HardSphere bit for bit; a continued run is the uninterrupted one; the Rotation output finds
// equipartition where energy is conserved (alpha = beta = 1); bad parameters and rows are named. The TC model
// and collapse detection are HardSphere's: at beta = -1 the TC model gives its bits, a dense rough inelastic
// cell collapses and is stopped, or goes on with on_collapse = tc. Rotation judges the ratio's steadiness:
// steady in homogeneous cooling while T_tr cools, and a start-up from spins at rest is found.
#include "expect_error.hpp"
#include "ricochet/generate/lattice.hpp"
#include "ricochet/results.hpp"
#include "ricochet/row_text.hpp"
#include "ricochet/text_util.hpp"
#include "test_support.hpp"

#include <boost/test/unit_test.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <filesystem>
#include <random>
#include <sstream>

using namespace ricochet;

namespace {

double value(const Results& r, const std::string& section, const std::string& name) {
    for (const auto& e : r.entries())
        if (e.section == section && e.name == name) return e.values.at(0);
    BOOST_FAIL("no " << section << "." << name << " in the results");
    return NAN;
}

using Attributes = std::vector<std::pair<std::string, std::string>>;

/// Replaces the interaction by RoughHardSphere with these parameters and angular velocities (one per particle).
void makeRough(System& sys, double alpha, double beta, double kappa, const std::vector<Vec3>& omega,
               const Attributes& more = {}) {
    ptree element;
    element.put("<xmlattr>.type", "RoughHardSphere");
    for (const auto& [name, text] : more) element.put("<xmlattr>." + name, text);
    element.put("<xmlattr>.alpha", formatDouble(alpha));
    element.put("<xmlattr>.beta", formatDouble(beta));
    element.put("<xmlattr>.kappa", formatDouble(kappa));
    std::string rows = "\n";
    for (std::size_t i = 0; i < omega.size(); ++i)
        rows += std::to_string(i) + ' ' + formatDouble(omega[i].x()) + ' ' + formatDouble(omega[i].y()) + ' ' +
                formatDouble(omega[i].z()) + '\n';
    element.put("AngularVelocities", rows);
    addPluginFromTree(sys, "Interaction", element, "test: ");
    sys.pendingEvents.clear();
}

/// The angular velocities the interaction saves.
std::vector<Vec3> angularVelocities(const Interaction& interaction) {
    ptree element;
    ConfigWriter writer(element);
    interaction.save(writer);
    std::istringstream in(elementText(element.get_child("AngularVelocities")));
    std::vector<Vec3> out;
    long long id = 0;
    Vec3 w;
    while (in >> id >> w.x() >> w.y() >> w.z()) out.push_back(w);
    return out;
}

/// A dilute two-species gas (masses 1 and 2.5, diameters 1 and 1.4): collisions of unequal spheres too.
std::unique_ptr<System> mixture(double density, double alpha, std::uint64_t seed) {
    LatticeSpec spec;
    spec.cells = {3, 3, 3};
    spec.density = density;
    spec.alpha = alpha;
    spec.seed = seed;
    spec.species = {{Species{"A", 1, 1}, 0.5}, {Species{"B", 2.5, 1.4}, 0.5}};
    return makeLatticeState(spec);
}

/// Replaces the interaction by HardSphere with these attributes.
void makeSmooth(System& sys, const Attributes& attributes) {
    ptree element;
    element.put("<xmlattr>.type", "HardSphere");
    for (const auto& [name, text] : attributes) element.put("<xmlattr>." + name, text);
    addPluginFromTree(sys, "Interaction", element, "test: ");
    sys.pendingEvents.clear();
}

bool sameParticles(const System& a, const System& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (a.particles[i].r != b.particles[i].r || a.particles[i].v != b.particles[i].v) return false;
    return true;
}

/// The densest, most inelastic sheared cell of the study (72 x 5 x 5 cells, n sigma^3 = 1, alpha = 0.4), rough
/// with beta = 0: it collapses within a few 10^4 collisions.
std::unique_ptr<System> collapsingCell(const Attributes& more) {
    LatticeSpec spec;
    spec.cells = {72, 5, 5};
    spec.density = 1.0;
    spec.alpha = 0.4;
    spec.shearRate = 1;
    spec.seed = 1;
    auto sys = makeLatticeState(spec);
    makeRough(*sys, 0.4, 0, 0.4, std::vector<Vec3>(sys->size(), Vec3::Zero()), more);
    return sys;
}

void expectSameParticles(const System& a, const System& b) {
    BOOST_REQUIRE_EQUAL(a.size(), b.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const Particle &p = a.particles[i], &q = b.particles[i];
        if (p.r != q.r || p.v != q.v || p.t != q.t || p.count != q.count) ++differ;
    }
    BOOST_TEST(differ == 0u, differ << " particles differ");
    BOOST_TEST(a.collisions == b.collisions);
    BOOST_TEST(a.now == b.now);
}

}  // namespace

BOOST_AUTO_TEST_SUITE(rough_spheres)

BOOST_AUTO_TEST_CASE(one_collision_loses_the_closed_form_energy) {
    auto sys = mixture(0.002, 1.0, 3);
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> uniform(0, 1);
    std::normal_distribution<double> gauss(0, 1);
    auto randomVec = [&] { return Vec3(gauss(rng), gauss(rng), gauss(rng)); };
    const Vec3 centre = 0.5 * sys->boundary->length();
    double worstLoss = 0, worstMomentum = 0, worstAngular = 0;
    for (int trial = 0; trial < 300; ++trial) {
        const double alpha = uniform(rng), beta = 2 * uniform(rng) - 1, kappa = 0.05 + 0.95 * uniform(rng);
        std::vector<Vec3> omega(sys->size(), Vec3::Zero());
        omega[0] = 2 * randomVec(), omega[1] = 2 * randomVec();
        makeRough(*sys, alpha, beta, kappa, omega);
        Particle& a = sys->particles[0];
        Particle& b = sys->particles[1];
        const double sigma = 0.5 * (sys->diameter(0) + sys->diameter(1));
        const Vec3 n = randomVec().normalized();
        a.t = b.t = sys->now;
        a.r = centre + 0.3 * randomVec();
        b.r = a.r - sigma * n;
        a.v = randomVec(), b.v = randomVec();
        if ((a.v - b.v).dot(n) > 0) std::swap(a.v, b.v);  // approaching
        const double mi = sys->mass(0), mj = sys->mass(1), mu = mi * mj / (mi + mj);
        const double ai = 0.5 * sys->diameter(0), aj = 0.5 * sys->diameter(1);
        const double Ii = kappa * mi * ai * ai, Ij = kappa * mj * aj * aj;
        // The closed form, from the velocities before.
        const Vec3 g = a.v - b.v - (ai * omega[0] + aj * omega[1]).cross(n);
        const Vec3 gt = g - g.dot(n) * n;
        const double muT = mu * kappa / (1 + kappa);
        const double closedForm =
            0.5 * mu * (1 - alpha * alpha) * g.dot(n) * g.dot(n) + 0.5 * muT * (1 - beta * beta) * gt.squaredNorm();
        auto energy = [&] { return test::kineticEnergy(*sys) + sys->interaction->storedEnergy(); };
        const Vec3 contact = b.r + aj * n;  // angular momentum about the contact point is kept
        auto angular = [&](const std::vector<Vec3>& w) {
            return Vec3(mi * (a.r - contact).cross(a.v) + mj * (b.r - contact).cross(b.v) + Ii * w[0] + Ij * w[1]);
        };
        const double e0 = energy();
        const Vec3 p0 = mi * a.v + mj * b.v, l0 = angular(omega);
        CollisionRecord rec;
        BOOST_REQUIRE(sys->interaction->collide(0, 1, sys->now, rec));
        const double e1 = energy();
        const auto after = angularVelocities(*sys->interaction);
        worstLoss = std::max(worstLoss, std::abs(e0 - e1 - closedForm) / e0);
        worstLoss = std::max(worstLoss, std::abs(rec.energyLoss - closedForm) / e0);
        worstMomentum = std::max(worstMomentum, (mi * a.v + mj * b.v - p0).norm() / p0.norm());
        worstAngular = std::max(worstAngular, (angular(after) - l0).norm() / (1 + l0.norm()));
        // The contact velocity obeys the rule: n.g' = -alpha n.g, g_t' = -beta g_t.
        const Vec3 g1 = a.v - b.v - (ai * after[0] + aj * after[1]).cross(n);
        BOOST_TEST(std::abs(g1.dot(n) + alpha * g.dot(n)) < 1e-12 * (1 + g.norm()));
        BOOST_TEST((g1 - g1.dot(n) * n + beta * gt).norm() < 1e-12 * (1 + g.norm()));
    }
    BOOST_TEST_MESSAGE("largest relative errors: energy " << worstLoss << ", momentum " << worstMomentum
                                                          << ", angular momentum " << worstAngular);
    BOOST_TEST(worstLoss < 1e-13);
    BOOST_TEST(worstMomentum < 1e-13);
    BOOST_TEST(worstAngular < 1e-13);
}

BOOST_AUTO_TEST_CASE(smooth_limit_is_hard_sphere_bit_for_bit) {
    for (const char* simd : {"avx512", "off"}) {
        test::ScopedEnv env("RICOCHET_SIMD", simd);
        auto smooth = test::lattice(5, 5, 5, 0.6, 0.9, 7);
        auto rough = test::lattice(5, 5, 5, 0.6, 0.9, 7);
        makeRough(*rough, 0.9, -1, 0.4, std::vector<Vec3>(rough->size(), Vec3(0.3, -1, 2)));
        test::runAndExport(*smooth, test::collisions(30000));
        test::runAndExport(*rough, test::collisions(30000));
        expectSameParticles(*smooth, *rough);
    }
    // Two species: the scalar prediction of unequal spheres.
    auto smooth = mixture(0.3, 0.8, 9);
    auto rough = mixture(0.3, 0.8, 9);
    makeRough(*rough, 0.8, -1, 0.4, std::vector<Vec3>(rough->size(), Vec3::Zero()));
    test::runAndExport(*smooth, test::collisions(20000));
    test::runAndExport(*rough, test::collisions(20000));
    expectSameParticles(*smooth, *rough);
}

BOOST_AUTO_TEST_CASE(continuation_is_exact) {
    const std::string dir = test::temporaryDirectory("rough_resume");
    auto make = [] {
        auto sys = test::lattice(4, 4, 4, 0.4, 0.9, 5);
        makeRough(*sys, 0.9, 0.4, 0.4, std::vector<Vec3>(sys->size(), Vec3(0.1, 0.2, -0.3)));
        return sys;
    };
    const std::string oneGo = test::runInPieces(dir, make, {20000}, "one");
    const std::string pieces = test::runInPieces(dir, make, {7000, 1, 12999}, "pieces");
    BOOST_TEST(oneGo == pieces, test::firstDifference(oneGo, pieces));
    BOOST_TEST(oneGo.find("<AngularVelocities>") != std::string::npos);
    BOOST_TEST(oneGo.find("<LastCollisions>") != std::string::npos);  // the collision history, exact too
    std::filesystem::remove_all(dir);
}

BOOST_AUTO_TEST_CASE(energy_is_shared_equally_when_it_is_conserved) {
    // alpha = beta = 1 conserves energy: translation and rotation come to equipartition (the predicted ratio
    // is exactly 1), and Thermo's energy balance counts the rotational energy.
    auto sys = test::lattice(5, 5, 5, 0.3, 1.0, 2);  // N = 500
    makeRough(*sys, 1, 1, 0.4, std::vector<Vec3>(sys->size(), Vec3::Zero()));
    addPluginSpec(*sys, "Output", "Rotation");
    test::runAndExport(*sys, test::collisions(5000));  // a few collisions per particle: equipartition
    const Results r = test::runAndReport(*sys, test::collisions(50000));
    const double ratio = value(r, "Rotation", "temperature_ratio");
    BOOST_TEST_MESSAGE("T_rot / T_tr = " << ratio << " +- " << r.find("temperature_ratio")->errors.at(0));
    BOOST_TEST(value(r, "Rotation", "temperature_ratio_theory") == 1.0, boost::test_tools::tolerance(1e-12));
    BOOST_TEST(std::abs(ratio - 1) < 0.03);
    BOOST_TEST(std::abs(value(r, "Thermo", "energy_relative_change")) < 1e-10);
    BOOST_TEST(value(r, "Thermo", "cooling") == 0.0);
    BOOST_TEST(test::minimumGap(*sys) > -1e-10);
}

// The TC model of smooth rough spheres is HardSphere's bit for bit, and it acts (without it the run differs).
BOOST_AUTO_TEST_CASE(tc_in_the_smooth_limit_is_hard_sphere_bit_for_bit) {
    const Attributes tc{{"tc", "0.004"}};
    auto smooth = test::lattice(5, 5, 5, 0.9, 0.5, 4);
    auto rough = test::lattice(5, 5, 5, 0.9, 0.5, 4);
    auto without = test::lattice(5, 5, 5, 0.9, 0.5, 4);
    makeSmooth(*smooth, {{"alpha", "0.5"}, {"tc", "0.004"}});
    makeRough(*rough, 0.5, -1, 0.4, std::vector<Vec3>(rough->size(), Vec3::Zero()), tc);
    makeRough(*without, 0.5, -1, 0.4, std::vector<Vec3>(without->size(), Vec3::Zero()));
    for (System* sys : {smooth.get(), rough.get(), without.get()}) test::runAndExport(*sys, test::collisions(40000));
    expectSameParticles(*smooth, *rough);
    BOOST_TEST(!sameParticles(*rough, *without));
}

// A rough inelastic cell that collapses is stopped with the diagnosis; with on_collapse = tc it goes on, with
// the TC model switched on (elastic and smooth within tc), and the results say when.
BOOST_AUTO_TEST_CASE(collapse_is_detected_and_tc_goes_on) {
    auto stopped = collapsingCell({});
    Scheduler first(*stopped);
    first.run(test::collisions(200000));
    BOOST_TEST_MESSAGE(stopped->stop.reason());
    BOOST_TEST(first.runCollisions() < 200000u);
    BOOST_TEST(stopped->stop.reason().find("inelastic collapse: particle ") == 0, stopped->stop.reason());
    BOOST_TEST(test::contains(stopped->stop.reason(), "beta nearer -1 or 1"), stopped->stop.reason());
    BOOST_TEST(test::minimumGap(*stopped) > -1e-9);

    auto going = collapsingCell({{"on_collapse", "tc"}});
    Scheduler second(*going);
    second.run(test::collisions(200000));
    BOOST_TEST(going->stop.reason().empty(), going->stop.reason());
    BOOST_TEST(second.runCollisions() == 200000u);
    Results r;
    second.report(r);
    BOOST_TEST(value(r, "RoughHardSphere", "tc") > 0);
    BOOST_TEST(value(r, "RoughHardSphere", "tc_switched_on_collision") == double(first.runCollisions()));
    BOOST_TEST(test::minimumGap(*going) > -1e-9);
    // An energy-conserving rough interaction (alpha = beta = 1) keeps no history at all.
    auto elastic = test::lattice(3, 3, 3, 0.5, 1.0, 2);
    makeRough(*elastic, 1, 1, 0.4, std::vector<Vec3>(elastic->size(), Vec3::Zero()),
              {{"collapse_collisions", "1"}, {"collapse_window", "1"}, {"tc", "1"}});
    test::runAndExport(*elastic, test::collisions(5000));
    BOOST_TEST(elastic->stop.reason().empty());
    ptree saved;
    ConfigWriter writer(saved);
    elastic->interaction->save(writer);
    BOOST_TEST(!saved.get_child_optional("LastCollisions"));
}

/// Homogeneous cooling of rough spheres from spins at the predicted ratio (N = 500, n sigma^3 = 0.2, alpha =
/// 0.9, beta = 0): the ratio is steady while T_tr falls; from spins at rest the ratio's start-up is found.
Results cooling(bool spinsAtRest, std::uint64_t collisions) {
    auto sys = test::lattice(5, 5, 5, 0.2, 0.9, 6);
    const double ratio = 0.5738;  // Huthmann & Zippelius at alpha = 0.9, beta = 0, kappa = 0.4 (doc/scenes.md)
    std::vector<Vec3> omega(sys->size(), Vec3::Zero());
    if (!spinsAtRest) {
        std::mt19937_64 rng(5);
        std::normal_distribution<double> gauss(0, 1);
        const double I = 0.4 / 4, spread = std::sqrt(ratio * test::kineticEnergy(*sys) * 2 / (3 * sys->size()) / I);
        for (Vec3& w : omega) w = spread * Vec3(gauss(rng), gauss(rng), gauss(rng));
    }
    makeRough(*sys, 0.9, 0, 0.4, omega);
    addPluginSpec(*sys, "Output", "Rotation:block_collisions=500");
    const Results r = test::runAndReport(*sys, test::collisions(collisions));
    return r;
}

BOOST_AUTO_TEST_CASE(ratio_steadiness_is_judged) {
    const Results steady = cooling(false, 20000);
    BOOST_TEST_MESSAGE("at the ratio: T_rot/T_tr = " << value(steady, "Rotation", "temperature_ratio") << ", steady "
                                                     << value(steady, "Rotation", "ratio_steady_state") << ", cooling "
                                                     << value(steady, "Rotation", "temperatures_cooling"));
    BOOST_TEST(value(steady, "Rotation", "ratio_steady_state") == 1.0);
    BOOST_TEST(value(steady, "Rotation", "temperatures_cooling") == 1.0);
    BOOST_TEST(value(steady, "Thermo", "cooling") == 1.0);
    const Results startUp = cooling(true, 20000);
    BOOST_TEST_MESSAGE("from rest: T_rot/T_tr = " << value(startUp, "Rotation", "temperature_ratio") << ", steady "
                                                  << value(startUp, "Rotation", "ratio_steady_state")
                                                  << ", transient collisions "
                                                  << value(startUp, "Rotation", "ratio_transient_collisions"));
    BOOST_TEST(value(startUp, "Rotation", "ratio_steady_state") == 0.0);
    BOOST_TEST(value(startUp, "Rotation", "ratio_transient_collisions") > 0);
}

BOOST_AUTO_TEST_CASE(bad_parameters_and_rows_are_named) {
    auto sys = test::lattice(2, 2, 2, 0.3);
    auto attempt = [&](const std::string& attribute, const std::string& value, const std::string& rows) {
        return test::inputErrorOf([&] {
            ptree element;
            element.put("<xmlattr>.type", "RoughHardSphere");
            if (!attribute.empty()) element.put("<xmlattr>." + attribute, value);
            if (!rows.empty()) element.put("AngularVelocities", rows);
            addPluginFromTree(*sys, "Interaction", element, "scene.xml: ");
        });
    };
    const std::string beta = attempt("beta", "1.5", "");
    BOOST_TEST(test::contains(beta, "beta"), beta);
    BOOST_TEST(test::contains(beta, "1.5"), beta);
    const std::string kappa = attempt("kappa", "0", "");
    BOOST_TEST(test::contains(kappa, "kappa"), kappa);
    const std::string few = attempt("", "", "0 1 2 3\n");
    BOOST_TEST(test::contains(few, "AngularVelocities"), few);
    BOOST_TEST(test::contains(few, "expected 32 rows"), few);
    const std::string order = attempt("", "", "1 0 0 0\n");
    BOOST_TEST(test::contains(order, "out of order"), order);
    const std::string text = attempt("", "", "0 x 0 0\n");
    BOOST_TEST(test::contains(text, "AngularVelocities"), text);
    // The Rotation output needs the rough interaction.
    const std::string output = test::inputErrorOf([&] {
        ptree element;
        element.put("<xmlattr>.type", "Rotation");
        addPluginFromTree(*sys, "Output", element, "scene.xml: ");
    });
    BOOST_TEST(test::contains(output, "RoughHardSphere"), output);
}

BOOST_AUTO_TEST_SUITE_END()
