// HardSphere's monodisperse prediction with AVX2, 4 candidates at a time. The scalar reference is
// HardSphere::predictImpl in hard_sphere.cpp; this gives the same bits (see hard_sphere_kernels.hpp).
#include "hard_sphere_kernels.hpp"

#ifdef RICOCHET_AVX2
#include <algorithm>
#include <cmath>
#include <cstring>

namespace ricochet::hard_sphere {

namespace {

/// The ids, the byte offsets of the records (id * 64) and the image codes of up to 4 packed candidates at
/// `entries`, lanes past `lanes` repeating the first; true if any is not the primary image. A whole group is
/// loaded as it is; the last, shorter one by a masked load, which reads nothing past the list's end. One
/// vector step instead of a scalar loop of ~50 instructions per group of 4 (callgrind).
RICOCHET_AVX2_TARGET bool unpackLanes(const std::uint32_t* entries, std::uint32_t lanes, std::uint32_t* j,
                                      std::uint32_t* bytes, std::uint8_t* image) {
    alignas(16) static constexpr std::int32_t tails[5][4] = {
        {0, 0, 0, 0}, {-1, 0, 0, 0}, {-1, -1, 0, 0}, {-1, -1, -1, 0}, {-1, -1, -1, -1}};
    __m128i raw;
    if (lanes == 4) {
        raw = _mm_loadu_si128(reinterpret_cast<const __m128i*>(entries));
    } else {
        const __m128i live = _mm_load_si128(reinterpret_cast<const __m128i*>(tails[lanes]));
        raw = _mm_maskload_epi32(reinterpret_cast<const int*>(entries), live);
        raw = _mm_blendv_epi8(_mm_shuffle_epi32(raw, 0), raw, live);
    }
    const __m128i codes = _mm_and_si128(raw, _mm_set1_epi32(int(Candidates::kImageMask)));
    const __m128i ids = _mm_srli_epi32(raw, Candidates::kImageBits);
    _mm_store_si128(reinterpret_cast<__m128i*>(j), ids);
    static_assert(sizeof(Particle) == 64, "a record is id * 64 bytes from the first");
    _mm_store_si128(reinterpret_cast<__m128i*>(bytes), _mm_slli_epi32(ids, 6));
    const __m128i packedCodes =
        _mm_shuffle_epi8(codes, _mm_setr_epi8(0, 4, 8, 12, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1));
    const int four = _mm_cvtsi128_si32(packedCodes);
    std::memcpy(image, &four, 4);
    const __m128i primary = _mm_cmpeq_epi32(codes, _mm_set1_epi32(ImageCode::kPrimary));
    return _mm_movemask_ps(_mm_castsi128_ps(primary)) != 0xF;
}

/// Lanes of a 4-bit mask as all-ones doubles, for blends.
RICOCHET_AVX2_TARGET __m256d laneMask(unsigned bits) {
    alignas(32) static constexpr std::int64_t table[16][4] = {
        {0, 0, 0, 0},   {-1, 0, 0, 0},   {0, -1, 0, 0},   {-1, -1, 0, 0},  {0, 0, -1, 0},  {-1, 0, -1, 0},
        {0, -1, -1, 0}, {-1, -1, -1, 0}, {0, 0, 0, -1},   {-1, 0, 0, -1},  {0, -1, 0, -1}, {-1, -1, 0, -1},
        {0, 0, -1, -1}, {-1, 0, -1, -1}, {0, -1, -1, -1}, {-1, -1, -1, -1}};
    return _mm256_load_pd(reinterpret_cast<const double*>(table[bits & 15]));
}

}  // namespace

/// predictAvx512 (hard_sphere_avx512.cpp) for processors with AVX2 only: 4 candidates at a time, the same
/// operations in the same order. The 4 records are read as two rows of 4 doubles each (r, v.x; v.y, v.z, t, -)
/// and transposed, which is cheaper than AVX2's gathers. Lanes past the end repeat the first candidate and are masked
/// off.
template <bool Packed>
RICOCHET_AVX2_TARGET PairEvent predictAvx2(const System& system, std::uint32_t i, const Candidates& c, double now,
                                           double contact2) {
    const Particle* particles = system.particles.data();
    const Particle& pi = particles[i];
    const Boundary& box = *system.boundary;
    const double* base = reinterpret_cast<const double*>(particles);
    // What only images and overlaps need is broadcast where they occur (rarely): held in vectors through the
    // loop, it was spilled to the stack at every prediction.
    const double offsetNow = box.slidingVelocity() != 0 ? box.offset(now) : 0.0;
    const __m256d rx = _mm256_set1_pd(pi.r.x()), ry = _mm256_set1_pd(pi.r.y()), rz = _mm256_set1_pd(pi.r.z());
    const __m256d vx = _mm256_set1_pd(pi.v.x()), vy = _mm256_set1_pd(pi.v.y()), vz = _mm256_set1_pd(pi.v.z());
    const __m256d vNow = _mm256_set1_pd(now), sigma2 = _mm256_set1_pd(contact2), zero = _mm256_setzero_pd();
    const __m256d minusTwo = _mm256_set1_pd(-2.0), margin = _mm256_set1_pd(1 + 1e-12);
    const ImageShifts& shifts = kImageShifts;
    PairEvent best{c.horizon, UINT32_MAX};
    const std::uint32_t n = std::uint32_t(c.size());
    for (std::uint32_t k = 0; k < n; k += 4) {
        const std::uint32_t lanes = std::min<std::uint32_t>(4, n - k);
        const unsigned live = (1u << lanes) - 1;
        alignas(16) std::uint32_t j[4];
        alignas(16) std::uint8_t image[4];
        bool imaged = false;
        const double *a, *b, *e, *f;
        if constexpr (Packed) {
            // Byte offsets of the records (packed ids are below 2^25: below 2^31 bytes), not ids to be scaled
            // here: the loads' addressing adds them to the base as they are.
            alignas(16) std::uint32_t bytes[4];
            imaged = unpackLanes(c.packed + k, lanes, j, bytes, image);
            const auto record = [base](std::uint32_t offset) {
                return reinterpret_cast<const double*>(reinterpret_cast<const char*>(base) + offset);
            };
            a = record(bytes[0]), b = record(bytes[1]), e = record(bytes[2]), f = record(bytes[3]);
        } else {
            for (std::uint32_t l = 0; l < 4; ++l) {
                const std::uint32_t s = k + (l < lanes ? l : 0);
                j[l] = c.ids[s];
                image[l] = c.images[s];
                imaged |= image[l] != ImageCode::kPrimary;
            }
            a = base + 8 * std::size_t(j[0]), b = base + 8 * std::size_t(j[1]), e = base + 8 * std::size_t(j[2]),
            f = base + 8 * std::size_t(j[3]);
        }
        // Rows (r.x r.y r.z v.x) and (v.y v.z t -) of the 4 records, transposed into one vector per field.
        const __m256d lo0 = _mm256_unpacklo_pd(_mm256_loadu_pd(a), _mm256_loadu_pd(b));
        const __m256d hi0 = _mm256_unpackhi_pd(_mm256_loadu_pd(a), _mm256_loadu_pd(b));
        const __m256d lo1 = _mm256_unpacklo_pd(_mm256_loadu_pd(e), _mm256_loadu_pd(f));
        const __m256d hi1 = _mm256_unpackhi_pd(_mm256_loadu_pd(e), _mm256_loadu_pd(f));
        const __m256d px = _mm256_permute2f128_pd(lo0, lo1, 0x20), py = _mm256_permute2f128_pd(hi0, hi1, 0x20);
        const __m256d pz = _mm256_permute2f128_pd(lo0, lo1, 0x31), qx = _mm256_permute2f128_pd(hi0, hi1, 0x31);
        const __m256d lo2 = _mm256_unpacklo_pd(_mm256_loadu_pd(a + 4), _mm256_loadu_pd(b + 4));
        const __m256d hi2 = _mm256_unpackhi_pd(_mm256_loadu_pd(a + 4), _mm256_loadu_pd(b + 4));
        const __m256d lo3 = _mm256_unpacklo_pd(_mm256_loadu_pd(e + 4), _mm256_loadu_pd(f + 4));
        const __m256d hi3 = _mm256_unpackhi_pd(_mm256_loadu_pd(e + 4), _mm256_loadu_pd(f + 4));
        const __m256d qy = _mm256_permute2f128_pd(lo2, lo3, 0x20), qz = _mm256_permute2f128_pd(hi2, hi3, 0x20);
        const __m256d tau = _mm256_sub_pd(vNow, _mm256_permute2f128_pd(lo2, lo3, 0x31));
        // The differences are taken the other way round (candidate less i): i's coordinates, for which there are
        // no registers left, are then read where they were spilled, as the operands of the subtractions. Each
        // difference is the exact negation of the scalar loop's (rounding to nearest is symmetric), and every
        // product below multiplies two differences (d . u, d . d, u . u), so the negations cancel and each
        // product and sum has the scalar loop's bits, but for the sign of a zero sum, which only the
        // comparisons with 0 see, alike.
        __m256d dx = _mm256_sub_pd(_mm256_add_pd(px, _mm256_mul_pd(qx, tau)), rx);
        __m256d dy = _mm256_sub_pd(_mm256_add_pd(py, _mm256_mul_pd(qy, tau)), ry);
        __m256d dz = _mm256_sub_pd(_mm256_add_pd(pz, _mm256_mul_pd(qz, tau)), rz);
        __m256d ux = _mm256_sub_pd(qx, vx), uy = _mm256_sub_pd(qy, vy), uz = _mm256_sub_pd(qz, vz);
        if (imaged) {  // as Boundary::applyImage, negated; adding +0 leaves the other lanes' nonzero bits unchanged
            const __m256d nx =
                _mm256_setr_pd(shifts.nx[image[0]], shifts.nx[image[1]], shifts.nx[image[2]], shifts.nx[image[3]]);
            const __m256d ny =
                _mm256_setr_pd(shifts.ny[image[0]], shifts.ny[image[1]], shifts.ny[image[2]], shifts.ny[image[3]]);
            const __m256d nz =
                _mm256_setr_pd(shifts.nz[image[0]], shifts.nz[image[1]], shifts.nz[image[2]], shifts.nz[image[3]]);
            const Vec3& L = box.length();
            dx = _mm256_add_pd(dx, _mm256_mul_pd(ny, _mm256_set1_pd(offsetNow)));
            dy = _mm256_add_pd(dy, _mm256_mul_pd(ny, _mm256_set1_pd(L.y())));
            ux = _mm256_add_pd(ux, _mm256_mul_pd(ny, _mm256_set1_pd(box.slidingVelocity())));
            dx = _mm256_add_pd(dx, _mm256_mul_pd(nx, _mm256_set1_pd(L.x())));
            dz = _mm256_add_pd(dz, _mm256_mul_pd(nz, _mm256_set1_pd(L.z())));
        }
        const __m256d rv =
            _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, ux), _mm256_mul_pd(dy, uy)), _mm256_mul_pd(dz, uz));
        const unsigned approaching = unsigned(_mm256_movemask_pd(_mm256_cmp_pd(rv, zero, _CMP_LT_OQ))) & live;
        // (No early exit when no lane approaches: one unpredictable branch fewer per 4 candidates costs less than
        // the few operations it saved; the test below leaves such groups out all the same.)
        const __m256d r2 =
            _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)), _mm256_mul_pd(dz, dz));
        const __m256d gap = _mm256_sub_pd(r2, sigma2);
        const unsigned overlapping = approaching & unsigned(_mm256_movemask_pd(_mm256_cmp_pd(gap, zero, _CMP_LE_OQ)));
        const __m256d bound =
            _mm256_mul_pd(_mm256_mul_pd(_mm256_mul_pd(minusTwo, rv), _mm256_set1_pd(best.time - now)), margin);
        const unsigned apart =
            approaching & ~overlapping & ~unsigned(_mm256_movemask_pd(_mm256_cmp_pd(gap, bound, _CMP_GT_OQ)));
        if (!(apart | overlapping)) continue;
        const __m256d v2 =
            _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(ux, ux), _mm256_mul_pd(uy, uy)), _mm256_mul_pd(uz, uz));
        const __m256d rvrv = _mm256_mul_pd(rv, rv);
        const __m256d discriminant = _mm256_sub_pd(rvrv, _mm256_mul_pd(v2, gap));
        // scalar: "if (discriminant < 0) continue", so NaN goes on (and loses every comparison below)
        const unsigned meeting = apart & ~unsigned(_mm256_movemask_pd(_mm256_cmp_pd(discriminant, zero, _CMP_LT_OQ)));
        __m256d dt = zero;
        if (meeting) {  // lanes not meeting are divided too, harmlessly: their results are never read
            dt = _mm256_div_pd(gap, _mm256_add_pd(_mm256_sub_pd(zero, rv), _mm256_sqrt_pd(discriminant)));
        }
        unsigned valid = meeting;
        if (overlapping) {  // see resolvable(): the same products in the same order
            const __m256d speed2 = _mm256_add_pd(
                _mm256_set1_pd((pi.v.x() * pi.v.x() + pi.v.y() * pi.v.y()) + pi.v.z() * pi.v.z()),
                _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(qx, qx), _mm256_mul_pd(qy, qy)), _mm256_mul_pd(qz, qz)));
            const __m256d limit = _mm256_mul_pd(_mm256_mul_pd(_mm256_set1_pd(kResolution * kResolution), r2), speed2);
            valid |= overlapping & unsigned(_mm256_movemask_pd(_mm256_cmp_pd(rvrv, limit, _CMP_GT_OQ)));
        }
        if (!valid) continue;
        const __m256d t = _mm256_add_pd(vNow, _mm256_blendv_pd(dt, zero, laneMask(overlapping)));
        // The earliest of the 4, then the lowest id among the lanes at that time. A NaN time never wins.
        valid &= unsigned(_mm256_movemask_pd(_mm256_cmp_pd(t, t, _CMP_ORD_Q)));
        const __m256d masked = _mm256_blendv_pd(_mm256_set1_pd(INFINITY), t, laneMask(valid));
        const __m256d m2 = _mm256_min_pd(masked, _mm256_permute2f128_pd(masked, masked, 0x01));
        const double earliest = _mm256_cvtsd_f64(_mm256_min_pd(m2, _mm256_permute_pd(m2, 0x5)));
        if (!(earliest <= best.time)) continue;
        const unsigned atEarliest =
            valid & unsigned(_mm256_movemask_pd(_mm256_cmp_pd(t, _mm256_set1_pd(earliest), _CMP_EQ_OQ)));
        for (unsigned m = atEarliest; m; m &= m - 1) {
            const std::uint32_t jl = j[__builtin_ctz(m)];
            if (earliest < best.time || jl < best.partner) best = {earliest, jl};
        }
    }
    return best.partner == UINT32_MAX ? PairEvent{} : best;
}

template PairEvent predictAvx2<true>(const System&, std::uint32_t, const Candidates&, double, double);
template PairEvent predictAvx2<false>(const System&, std::uint32_t, const Candidates&, double, double);

}  // namespace ricochet::hard_sphere
#endif
