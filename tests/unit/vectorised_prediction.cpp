// The AVX-512 hot loops (HardSphere predictions and NeighbourList rebuilds; simd = true, the default, where
// the processor has it) give the same trajectory to the last bit as the scalar ones (simd = false):
// periodic images, Lees-Edwards, inelastic; with the lists' packed candidates, CellList's gathered ones and
// CellList's stencil rows (which hold the particle itself).
#include "generate.hpp"
#include "ricochet/scheduler.hpp"
#include "test_support.hpp"

#include <boost/test/unit_test.hpp>

#include <cstring>
#include <string>

using namespace ricochet;

namespace {

std::unique_ptr<System> make(const LatticeSpec& spec, const std::string& interaction, const std::string& lists) {
    auto sys = makeLatticeState(spec);
    addPluginSpec(*sys, "Interaction", interaction);
    addPluginSpec(*sys, "Neighbourhood", lists);
    return sys;
}

/// Runs the same start with both prediction paths; every particle must agree bit for bit.
void sameBits(const LatticeSpec& spec, const std::string& alpha, std::uint64_t collisions, const std::string& neighbourhood) {
    BOOST_TEST_CONTEXT(neighbourhood) {
    const bool lists = neighbourhood == "NeighbourList";
    auto vectorised = make(spec, "HardSphere:alpha=" + alpha, neighbourhood);
    auto scalar = make(spec, "HardSphere:alpha=" + alpha + ",simd=false", lists ? "NeighbourList:simd=false" : neighbourhood);
    for (System* sys : {vectorised.get(), scalar.get()}) Scheduler(*sys).run(test::collisions(collisions));
    BOOST_REQUIRE_EQUAL(vectorised->size(), scalar->size());
    BOOST_TEST(vectorised->collisions == scalar->collisions);
    BOOST_TEST(std::memcmp(&vectorised->now, &scalar->now, sizeof(double)) == 0);
    std::size_t differing = 0;
    for (std::size_t i = 0; i < scalar->size(); ++i)
        if (std::memcmp(&vectorised->particles[i], &scalar->particles[i], sizeof(Particle)) != 0) ++differing;
    BOOST_TEST(differing == 0u);
    }
}
const char* const kNeighbourhoods[] = {"NeighbourList", "CellList", "CellList:stencils=true"};

}  // namespace

BOOST_AUTO_TEST_CASE(reports_the_path_taken) {
#if defined(__x86_64__) && defined(__GNUC__)
    BOOST_TEST_MESSAGE("AVX-512 prediction available on this processor: "
                       << (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") ? "yes" : "no"));
#endif
    BOOST_TEST(true);
}

BOOST_AUTO_TEST_CASE(periodic_dense_small_box_same_bits) {
    LatticeSpec spec;
    spec.cells = {5, 5, 5};  // N = 500, L = 8.2: a quarter of the candidates are images
    spec.density = 0.9;
    spec.seed = 11;
    for (const char* neighbourhood : kNeighbourhoods) sameBits(spec, "1", 60000, neighbourhood);
}

BOOST_AUTO_TEST_CASE(sheared_inelastic_same_bits) {
    LatticeSpec spec;
    spec.cells = {12, 3, 3};  // N = 432, 4:1:1, Lees-Edwards
    spec.density = 0.7;
    spec.alpha = 0.7;
    spec.shearRate = 1;
    spec.seed = 12;
    for (const char* neighbourhood : kNeighbourhoods) sameBits(spec, "0.7", 60000, neighbourhood);
}
