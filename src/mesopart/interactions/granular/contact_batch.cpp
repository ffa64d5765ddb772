#include "mesopart/interactions/granular/contact_batch.hpp"

#include <cmath>
#include <cstring>
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

#include "mesopart/core/error.hpp"
#include "mesopart/interactions/granular/contact_batch_kernel.hpp"

namespace mesopart {

#if defined(__x86_64__) || defined(__i386__)
// contact_batch_avx2.cpp.
void evaluate_contact_batch_avx2(const ContactBatchParams& params, ContactBatch& batch);
#endif

namespace {

// The portable square root: two SSE2 square roots (x86-64 baseline), or one per lane.
struct PortableSqrt {
  [[gnu::always_inline]] static Lanes apply(Lanes a) {
#if defined(__SSE2__)
    __m128d lo, hi;
    std::memcpy(&lo, &a, sizeof lo);
    std::memcpy(&hi, reinterpret_cast<const char*>(&a) + sizeof lo, sizeof hi);
    lo = _mm_sqrt_pd(lo);
    hi = _mm_sqrt_pd(hi);
    Lanes out;
    std::memcpy(&out, &lo, sizeof lo);
    std::memcpy(reinterpret_cast<char*>(&out) + sizeof lo, &hi, sizeof hi);
    return out;
#else
    return Lanes{std::sqrt(a[0]), std::sqrt(a[1]), std::sqrt(a[2]), std::sqrt(a[3])};
#endif
  }
};

// Lanes past the last contact get copies of lane 0: finite inputs, results never read.
void pad_batch(ContactBatch& b) {
  if (b.count <= 0) return;
  double* arrays[] = {b.dx,  b.dy,  b.dz, b.dvx, b.dvy, b.dvz, b.wix, b.wiy, b.wiz, b.wjx,
                      b.wjy, b.wjz, b.ri, b.rj,  b.mi,  b.mj,  b.xix, b.xiy, b.xiz};
  for (int l = b.count; l % kLanes != 0; ++l) {
    for (double* a : arrays) a[l] = a[0];
    b.law[l] = b.law[0];
  }
}

// The slow twin: GranularPair's kinematics and contact_force(), one contact at a time.
void evaluate_batch_reference(const ContactBatchParams& params, ContactBatch& b) {
  const ContactSettings& s = params.settings;
  for (int l = 0; l < b.count; ++l) {
    const LawConstants& c = params.laws[params.uniform_law ? 0 : b.law[l]];
    const Vec3 d{b.dx[l], b.dy[l], b.dz[l]};
    const double r = std::sqrt(norm2(d));
    const Vec3 n = d * (1.0 / r);
    ContactState state;
    state.overlap = b.ri[l] + b.rj[l] - r;
    state.r_star = effective(b.ri[l], b.rj[l]);
    state.m_star = effective(b.mi[l], b.mj[l]);
    const double lever_i = b.ri[l] - 0.5 * state.overlap;
    const double lever_j = b.rj[l] - 0.5 * state.overlap;
    const Vec3 spin_i{b.wix[l], b.wiy[l], b.wiz[l]}, spin_j{b.wjx[l], b.wjy[l], b.wjz[l]};
    const Vec3 v_rel =
        Vec3{b.dvx[l], b.dvy[l], b.dvz[l]} - cross(spin_i * lever_i + spin_j * lever_j, n);
    state.v_n = dot(v_rel, n);
    state.v_t = v_rel - n * state.v_n;
    Vec3 xi{b.xix[l], b.xiy[l], b.xiz[l]};
    const ContactForce cf = contact_force(s, c, state, n, xi, params.dt);
    const Vec3 force = n * cf.f_n + cf.f_t;
    const Vec3 n_cross_ft = cross(n, cf.f_t);
    const Vec3 ti = -(n_cross_ft * lever_i), tj = -(n_cross_ft * lever_j);
    b.xix[l] = xi.x, b.xiy[l] = xi.y, b.xiz[l] = xi.z;
    b.fx[l] = force.x, b.fy[l] = force.y, b.fz[l] = force.z;
    b.fn[l] = cf.f_n;
    b.sliding[l] = cf.sliding ? 1.0 : 0.0;
    b.vtx[l] = state.v_t.x, b.vty[l] = state.v_t.y, b.vtz[l] = state.v_t.z;
    b.ftx[l] = cf.f_t.x, b.fty[l] = cf.f_t.y, b.ftz[l] = cf.f_t.z;
    b.tix[l] = ti.x, b.tiy[l] = ti.y, b.tiz[l] = ti.z;
    b.tjx[l] = tj.x, b.tjy[l] = tj.y, b.tjz[l] = tj.z;
    if (params.energy) b.energy[l] = elastic_energy(s, c, state, cf.kt, xi);
  }
}

}  // namespace

bool batch_isa_available(BatchIsa isa) {
  if (isa != BatchIsa::avx2) return true;
#if defined(__x86_64__) || defined(__i386__)
  return __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}

BatchIsa best_batch_isa() {
  return batch_isa_available(BatchIsa::avx2) ? BatchIsa::avx2 : BatchIsa::portable;
}

void evaluate_contact_batch(const ContactBatchParams& params, ContactBatch& batch, BatchIsa isa) {
  if (isa == BatchIsa::reference) {
    evaluate_batch_reference(params, batch);
    return;
  }
  pad_batch(batch);
#if defined(__x86_64__) || defined(__i386__)
  if (isa == BatchIsa::avx2) {
    if (!batch_isa_available(BatchIsa::avx2))
      throw Error("the AVX2 contact kernel was asked for on a CPU without AVX2", "pair.granular");
    evaluate_contact_batch_avx2(params, batch);
    return;
  }
#else
  if (isa == BatchIsa::avx2)
    throw Error("the AVX2 contact kernel is not in this build", "pair.granular");
#endif
  evaluate_batch<PortableSqrt>(params, batch);
}

}  // namespace mesopart
