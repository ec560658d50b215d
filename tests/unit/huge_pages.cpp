// HugePageAllocator (ricochet/huge_pages.hpp): the alignment of T for small and large sizes, 2 MiB-aligned large
// allocations advised for huge pages, containers that behave like std::vector, large mappings returned on free.
#include "ricochet/huge_pages.hpp"
#include "ricochet/particle.hpp"

#include <boost/test/unit_test.hpp>

#include <cstdint>
#include <fstream>
#include <numeric>
#include <sstream>
#include <string>

#if defined(__linux__)
#include <cerrno>
#include <sys/mman.h>
#include <unistd.h>
#endif

using namespace ricochet;

namespace {

bool alignedTo(const void* p, std::size_t a) { return reinterpret_cast<std::uintptr_t>(p) % a == 0; }

#if defined(__linux__)
/// The VmFlags line of the mapping holding p in /proc/self/smaps ("" if not found).
std::string vmFlagsOf(const void* p) {
    std::ifstream smaps("/proc/self/smaps");
    const auto a = reinterpret_cast<std::uintptr_t>(p);
    std::string line;
    bool inside = false;
    while (std::getline(smaps, line)) {
        std::uintptr_t lo = 0, hi = 0;
        char dash = 0;
        std::istringstream head(line);
        if (head >> std::hex >> lo >> dash >> hi && dash == '-') inside = lo <= a && a < hi;
        else if (inside && line.rfind("VmFlags:", 0) == 0) return line;
    }
    return "";
}

bool hugePagesOnOffer() {
    std::ifstream f("/sys/kernel/mm/transparent_hugepage/enabled");
    std::string s;
    std::getline(f, s);
    return !s.empty() && s.find("[never]") == std::string::npos;
}
#endif

}  // namespace

BOOST_AUTO_TEST_SUITE(huge_pages)

BOOST_AUTO_TEST_CASE(alignment_small_and_large) {
    HugePageAllocator<Particle> particles;
    for (std::size_t n : {1, 3, 100, 16383, 16384, 40000, 100000}) {  // 16384 * 64 B = the 1 MiB threshold
        Particle* p = particles.allocate(n);
        BOOST_TEST(alignedTo(p, alignof(Particle)), "n = " << n);
        if (n * sizeof(Particle) >= kHugePageThreshold) BOOST_TEST(alignedTo(p, kHugePageSize), "n = " << n);
        p[0].count = 1, p[n - 1].count = 2;  // the whole range is usable
        particles.deallocate(p, n);
    }
    HugePageAllocator<std::uint32_t> words;
    for (std::size_t n : {1, 7, 262143, 262144, 1000001}) {
        std::uint32_t* p = words.allocate(n);
        BOOST_TEST(alignedTo(p, alignof(std::uint32_t)));
        if (n * 4 >= kHugePageThreshold) BOOST_TEST(alignedTo(p, kHugePageSize), "n = " << n);
        p[0] = 1, p[n - 1] = 2;
        words.deallocate(p, n);
    }
}

BOOST_AUTO_TEST_CASE(stateless_and_equal) {
    HugePageAllocator<double> a;
    HugePageAllocator<Particle> b(a);
    BOOST_TEST((a == b));
    BOOST_TEST(!(a != b));
    static_assert(std::allocator_traits<HugePageAllocator<int>>::is_always_equal::value);
    static_assert(sizeof(LargeVector<Particle>) == sizeof(std::vector<Particle>));
}

BOOST_AUTO_TEST_CASE(containers) {
    LargeVector<Particle> v;
    for (std::uint32_t i = 0; i < 50000; ++i) {  // grows through the threshold: small, then huge, storage
        Particle p;
        p.r = p.v = Vec3::Zero();
        p.count = i;
        v.push_back(p);
        if ((i & (i + 1)) == 0) BOOST_TEST(alignedTo(v.data(), alignof(Particle)));
    }
    BOOST_TEST(alignedTo(v.data(), kHugePageSize));
    bool ok = true;
    for (std::uint32_t i = 0; i < v.size(); ++i) ok = ok && v[i].count == i;
    BOOST_TEST(ok);

    LargeVector<Particle> copy = v;  // copy: same contents, storage of its own
    BOOST_TEST(copy.size() == v.size());
    BOOST_TEST(copy.data() != v.data());
    BOOST_TEST(copy.back().count == 49999u);
    copy.resize(10);  // shrink, then give the memory back
    copy.shrink_to_fit();
    BOOST_TEST(copy.size() == 10u);
    BOOST_TEST(copy[9].count == 9u);

    LargeVector<std::uint32_t> w(1000, 7);
    w.resize(3000000, 1);  // 12 MB
    BOOST_TEST(alignedTo(w.data(), kHugePageSize));
    BOOST_TEST(w[999] == 7u);
    BOOST_TEST(w[1000] == 1u);
    BOOST_TEST(std::accumulate(w.begin(), w.end(), std::uint64_t(0)) == 7u * 1000 + 2999000u);
    w.assign(5, 3);
    BOOST_TEST(w.size() == 5u);
    LargeVector<std::uint32_t> moved = std::move(w);
    BOOST_TEST(moved.size() == 5u);
    moved.swap(w);
    BOOST_TEST(w.size() == 5u);
    BOOST_TEST(moved.empty());
}

#if defined(__linux__)
BOOST_AUTO_TEST_CASE(advised_and_returned) {
    HugePageAllocator<std::uint32_t> words;
    const std::size_t n = 3 * kHugePageSize / 4 + 5;  // 3 MiB and a bit: rounded up to 4 MiB
    std::uint32_t* p = words.allocate(n);
    BOOST_REQUIRE(alignedTo(p, kHugePageSize));
    const std::string flags = vmFlagsOf(p);
    if (hugePagesOnOffer() && !flags.empty()) BOOST_TEST(flags.find(" hg") != std::string::npos, flags);
    unsigned char resident[1024];
    const std::size_t page = std::size_t(sysconf(_SC_PAGESIZE)), span = 4 * (std::size_t(1) << 20);
    BOOST_REQUIRE(span / page <= sizeof resident);
    BOOST_TEST(mincore(p, span, resident) == 0);  // mapped, rounding included
    words.deallocate(p, n);
    errno = 0;
    BOOST_TEST(mincore(p, span, resident) == -1);  // and unmapped after: nothing kept
    BOOST_TEST(errno == ENOMEM);
}
#endif

BOOST_AUTO_TEST_SUITE_END()
