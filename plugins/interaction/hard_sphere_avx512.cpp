// HardSphere's monodisperse prediction with AVX-512, 8 candidates at a time. The scalar reference is
// HardSphere::predictImpl in hard_sphere.cpp; this gives the same bits (see hard_sphere_kernels.hpp).
#include "hard_sphere_kernels.hpp"

#ifdef RICOCHET_AVX512
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>

namespace ricochet::hard_sphere {

static_assert(offsetof(Particle, r) == 0 && offsetof(Particle, v) == 3 * sizeof(double) &&
                  offsetof(Particle, t) == 6 * sizeof(double) && sizeof(Particle) == 8 * sizeof(double) &&
                  alignof(Particle) == 64,
              "predictAvx512 reads r, v and t as doubles 0-6 of each aligned 64-byte particle record");

namespace {

/// Fields 0-6 of 8 records (r, v, t), one vector per field.
struct Fields {
    __m512d f[7];
};

/// The 8 records at `records + bytes[l]`, each one aligned 64-byte load, transposed (three rounds of 8
/// shuffles), in place of a gather per field (doc/performance.md, "Vector predictions and their dispatch").
[[gnu::always_inline]] RICOCHET_AVX512_TARGET inline Fields transposeRecords(const char* records,
                                                                             const std::uint32_t* bytes) {
    // (The maskz forms throughout: GCC 12's plain ones warn of an uninitialised operand inside its own header.)
    const __mmask8 all = 0xff;
    __m512d a[8];
    for (int l = 0; l < 8; ++l) a[l] = _mm512_load_pd(records + bytes[l]);
    __m512d t[8], u[8];
    for (int l = 0; l < 8; l += 2) {  // t[l]: fields 0, 2, 4, 6 of records l and l + 1; t[l + 1]: 1, 3, 5, 7
        t[l] = _mm512_maskz_unpacklo_pd(all, a[l], a[l + 1]);
        t[l + 1] = _mm512_maskz_unpackhi_pd(all, a[l], a[l + 1]);
    }
    constexpr int kEven = _MM_SHUFFLE(2, 0, 2, 0), kOdd = _MM_SHUFFLE(3, 1, 3, 1);
    for (int h = 0; h < 8; h += 4)  // records h .. h + 3: u[h] fields 0, 4; u[h + 1] 2, 6; u[h + 2] 1, 5; u[h + 3] 3, 7
        for (int o = 0; o < 2; ++o) {
            u[h + 2 * o] = _mm512_maskz_shuffle_f64x2(all, t[h + o], t[h + o + 2], kEven);
            u[h + 2 * o + 1] = _mm512_maskz_shuffle_f64x2(all, t[h + o], t[h + o + 2], kOdd);
        }
    Fields out;
    out.f[0] = _mm512_maskz_shuffle_f64x2(all, u[0], u[4], kEven);
    out.f[4] = _mm512_maskz_shuffle_f64x2(all, u[0], u[4], kOdd);
    out.f[2] = _mm512_maskz_shuffle_f64x2(all, u[1], u[5], kEven);
    out.f[6] = _mm512_maskz_shuffle_f64x2(all, u[1], u[5], kOdd);
    out.f[1] = _mm512_maskz_shuffle_f64x2(all, u[2], u[6], kEven);
    out.f[5] = _mm512_maskz_shuffle_f64x2(all, u[2], u[6], kOdd);
    out.f[3] = _mm512_maskz_shuffle_f64x2(all, u[3], u[7], kEven);
    return out;
}

/// The offsets (nx, ny, nz) of 8 image codes as doubles, ImageCode::nx, ny and nz in integer arithmetic:
/// c / 15 and c / 5 as (c * 4370) >> 16 and (c * 13108) >> 16, exact for every code below 128, in place of a
/// gather from a table per axis; the primary image gives +0 on every axis.
struct ImageShift {
    __m512d x, y, z;
};
[[gnu::always_inline]] RICOCHET_AVX512_TARGET inline ImageShift decodeImages(__m256i code) {
    const __m256i by15 = _mm256_srli_epi32(_mm256_mullo_epi32(code, _mm256_set1_epi32(4370)), 16);
    const __m256i by5 = _mm256_srli_epi32(_mm256_mullo_epi32(code, _mm256_set1_epi32(13108)), 16);
    const __m256i nx =
        _mm256_sub_epi32(_mm256_sub_epi32(code, _mm256_mullo_epi32(by5, _mm256_set1_epi32(5))), _mm256_set1_epi32(2));
    const __m256i ny =
        _mm256_sub_epi32(_mm256_sub_epi32(by5, _mm256_mullo_epi32(by15, _mm256_set1_epi32(3))), _mm256_set1_epi32(1));
    const __m256i nz = _mm256_sub_epi32(by15, _mm256_set1_epi32(1));
    const __mmask8 all = 0xff;
    return {_mm512_maskz_cvtepi32_pd(all, nx), _mm512_maskz_cvtepi32_pd(all, ny), _mm512_maskz_cvtepi32_pd(all, nz)};
}

}  // namespace

/// HardSphere::predictImpl<true, Packed> (hard_sphere.cpp) for 8 candidates at a time: the same operations in
/// the same order on each lane (no fused multiply-add: -ffp-contract=off), so every candidate's time has the
/// same bits as on the scalar path. Both drop a pair whose lower bound already exceeds the best time by a relative
/// 1e-12 before the square root and division (here the best as of the start of the 8; the scalar loop's is updated pair
/// by pair), which could only matter for two times equal to the last bit with the skipped one having the lower id: the
/// minimum over (time, id) is otherwise the same.
template <bool Packed>
RICOCHET_AVX512_TARGET PairEvent predictAvx512(const System& system, std::uint32_t i, const Candidates& c, double now,
                                               double contact2) {
    const Particle* particles = system.particles.data();
    const Particle& pi = particles[i];
    const Boundary& box = *system.boundary;
    const double* base = reinterpret_cast<const double*>(particles);
    const __m512d offset = _mm512_set1_pd(box.slidingVelocity() != 0 ? box.offset(now) : 0.0);
    const __m512d Lx = _mm512_set1_pd(box.length().x()), Ly = _mm512_set1_pd(box.length().y()),
                  Lz = _mm512_set1_pd(box.length().z()), slide = _mm512_set1_pd(box.slidingVelocity());
    const __m512d rx = _mm512_set1_pd(pi.r.x()), ry = _mm512_set1_pd(pi.r.y()), rz = _mm512_set1_pd(pi.r.z());
    const __m512d vx = _mm512_set1_pd(pi.v.x()), vy = _mm512_set1_pd(pi.v.y()), vz = _mm512_set1_pd(pi.v.z());
    const __m512d vNow = _mm512_set1_pd(now), sigma2 = _mm512_set1_pd(contact2), zero = _mm512_setzero_pd();
    const double speedI2 = (pi.v.x() * pi.v.x() + pi.v.y() * pi.v.y()) + pi.v.z() * pi.v.z();
    const __m512d resolution = _mm512_set1_pd(kResolution * kResolution);
    const __m512d minusTwo = _mm512_set1_pd(-2.0), margin = _mm512_set1_pd(1 + 1e-12);
    const __m256i imageMask = _mm256_set1_epi32(int(Candidates::kImageMask));
    const __m256i primary = _mm256_set1_epi32(ImageCode::kPrimary);
    PairEvent best{c.horizon, UINT32_MAX};
    alignas(32) std::uint32_t partners[8];
    const std::uint32_t n = std::uint32_t(c.size());
    for (std::uint32_t k = 0; k < n; k += 8) {
        const std::uint32_t lanes = std::min<std::uint32_t>(8, n - k);
        const __mmask8 live = __mmask8((1u << lanes) - 1);
        __m256i j, image;
        if constexpr (Packed) {
            const __m256i entries = _mm256_maskz_loadu_epi32(live, c.packed + k);
            j = _mm256_srli_epi32(entries, Candidates::kImageBits);
            image = _mm256_and_si256(entries, imageMask);
        } else {
            j = _mm256_maskz_loadu_epi32(live, c.ids.data() + k);
            std::uint64_t codes = 0;  // 8 image bytes, without reading past the end of the vector
            std::memcpy(&codes, c.images.data() + k, lanes);
            image = _mm256_cvtepu8_epi32(_mm_cvtsi64_si128(std::int64_t(codes)));
        }
        // Lanes past the end read particle 0's record, and are masked off.
        alignas(32) std::uint32_t bytes[8];
        _mm256_store_si256(reinterpret_cast<__m256i*>(bytes), _mm256_slli_epi32(j, 6));
        const Fields p = transposeRecords(reinterpret_cast<const char*>(base), bytes);
        const __m512d px = p.f[0], py = p.f[1], pz = p.f[2], qx = p.f[3], qy = p.f[4], qz = p.f[5];
        const __m512d tau = _mm512_sub_pd(vNow, p.f[6]);
        __m512d dx = _mm512_sub_pd(rx, _mm512_add_pd(px, _mm512_mul_pd(qx, tau)));
        __m512d dy = _mm512_sub_pd(ry, _mm512_add_pd(py, _mm512_mul_pd(qy, tau)));
        __m512d dz = _mm512_sub_pd(rz, _mm512_add_pd(pz, _mm512_mul_pd(qz, tau)));
        __m512d ux = _mm512_sub_pd(vx, qx), uy = _mm512_sub_pd(vy, qy), uz = _mm512_sub_pd(vz, qz);
        const __mmask8 imaged = _mm256_mask_cmpneq_epi32_mask(live, image, primary);
        if (imaged) {  // as Boundary::applyImage; subtracting +0 leaves the other lanes' bits unchanged
            const ImageShift n = decodeImages(image);
            const __m512d nx = n.x, ny = n.y, nz = n.z;
            dx = _mm512_sub_pd(dx, _mm512_mul_pd(ny, offset));
            dy = _mm512_sub_pd(dy, _mm512_mul_pd(ny, Ly));
            ux = _mm512_sub_pd(ux, _mm512_mul_pd(ny, slide));
            dx = _mm512_sub_pd(dx, _mm512_mul_pd(nx, Lx));
            dz = _mm512_sub_pd(dz, _mm512_mul_pd(nz, Lz));
        }
        const __m512d rv =
            _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, ux), _mm512_mul_pd(dy, uy)), _mm512_mul_pd(dz, uz));
        // (No early exit when no lane approaches, as in predictAvx2: the test below leaves such groups out all
        // the same, and the branch cost more than it saved, 1.017 on the sheared study box.)
        const __mmask8 approaching = _mm512_mask_cmp_pd_mask(live, rv, zero, _CMP_LT_OQ);
        const __m512d r2 =
            _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
        const __m512d gap = _mm512_sub_pd(r2, sigma2);
        const __mmask8 overlapping = _mm512_mask_cmp_pd_mask(approaching, gap, zero, _CMP_LE_OQ);
        // As the scalar loop: dt >= gap / (-2 rv), so a pair whose bound exceeds the best so far cannot win.
        const __m512d bound =
            _mm512_mul_pd(_mm512_mul_pd(_mm512_mul_pd(minusTwo, rv), _mm512_set1_pd(best.time - now)), margin);
        const __mmask8 apart = approaching & ~overlapping & ~_mm512_cmp_pd_mask(gap, bound, _CMP_GT_OQ);
        if (!(apart | overlapping)) continue;
        const __m512d v2 =
            _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(ux, ux), _mm512_mul_pd(uy, uy)), _mm512_mul_pd(uz, uz));
        const __m512d rvrv = _mm512_mul_pd(rv, rv);
        const __m512d discriminant = _mm512_sub_pd(rvrv, _mm512_mul_pd(v2, gap));
        // scalar: "if (discriminant < 0) continue", so NaN goes on (and loses every comparison below)
        const __mmask8 meeting = apart & ~_mm512_cmp_pd_mask(discriminant, zero, _CMP_LT_OQ);
        const __m512d dt =
            meeting
                ? _mm512_maskz_div_pd(
                      meeting, gap, _mm512_add_pd(_mm512_sub_pd(zero, rv), _mm512_maskz_sqrt_pd(meeting, discriminant)))
                : zero;
        __mmask8 valid = meeting;
        if (overlapping) {  // see resolvable(): the same products in the same order
            const __m512d speed2 = _mm512_add_pd(
                _mm512_set1_pd(speedI2),
                _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(qx, qx), _mm512_mul_pd(qy, qy)), _mm512_mul_pd(qz, qz)));
            const __m512d limit = _mm512_mul_pd(_mm512_mul_pd(resolution, r2), speed2);
            valid |= _mm512_mask_cmp_pd_mask(overlapping, rvrv, limit, _CMP_GT_OQ);
        }
        if (!valid) continue;
        const __m512d t = _mm512_add_pd(vNow, _mm512_mask_blend_pd(overlapping, dt, zero));
        // The earliest of the 8, then the lowest id among the lanes at that time (ties are rare). A NaN time
        // never wins, as on the scalar path.
        valid &= _mm512_cmp_pd_mask(t, t, _CMP_ORD_Q);
        const __m512d masked = _mm512_mask_blend_pd(valid, _mm512_set1_pd(INFINITY), t);
        // (The maskz forms: GCC 12's plain ones warn of an uninitialised operand inside its own header.)
        const __mmask8 all = 0xff;
        const __m512d m4 =
            _mm512_maskz_min_pd(all, masked, _mm512_maskz_shuffle_f64x2(all, masked, masked, _MM_SHUFFLE(1, 0, 3, 2)));
        const __m512d m2 =
            _mm512_maskz_min_pd(all, m4, _mm512_maskz_shuffle_f64x2(all, m4, m4, _MM_SHUFFLE(2, 3, 0, 1)));
        const double earliest = _mm512_cvtsd_f64(_mm512_maskz_min_pd(all, m2, _mm512_maskz_permute_pd(all, m2, 0x55)));
        if (!(earliest <= best.time)) continue;
        _mm256_store_si256(reinterpret_cast<__m256i*>(partners), j);
        for (unsigned m = _mm512_mask_cmp_pd_mask(valid, t, _mm512_set1_pd(earliest), _CMP_EQ_OQ); m; m &= m - 1) {
            const std::uint32_t jl = partners[__builtin_ctz(m)];
            if (earliest < best.time || jl < best.partner) best = {earliest, jl};
        }
    }
    return best.partner == UINT32_MAX ? PairEvent{} : best;
}

template PairEvent predictAvx512<true>(const System&, std::uint32_t, const Candidates&, double, double);
template PairEvent predictAvx512<false>(const System&, std::uint32_t, const Candidates&, double, double);

}  // namespace ricochet::hard_sphere
#endif
