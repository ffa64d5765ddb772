// The batch contact kernel's body, for contact_batch.cpp (portable) and contact_batch_avx2.cpp
// (included there after `#pragma GCC target("avx2")`, so that everything here compiles for
// AVX2). Internal: include nowhere else. Its only include is the law (contact_law.hpp, which
// includes nothing): an including file includes what this needs (contact_batch.hpp, <cstring>)
// BEFORE any target pragma, because a standard-library inline function first compiled under
// the pragma would be AVX2 code that the linker may then pick for every caller. For the same
// reason everything here has internal linkage (anonymous namespace), and the law's templates
// are instantiated here only with this file's lane types: the two files' copies never merge.
//
// Lanes are GCC vector extensions (4 doubles): the operators are IEEE per lane, the ternary
// `mask ? a : b` is a per-lane select, and `Sqrt` supplies the one operation C++ has no
// operator for. Both variants compute the same operations in the same order, without FMA.
// The law is contact_law.hpp's, instantiated for lanes (contact_force() instantiates it for
// doubles); the kinematics are GranularPair's, in the order of the reference twin
// (contact_batch.cpp).

// Without AVX, GCC notes that passing 32-byte vectors by value has an ABI of its own: these
// functions have internal linkage and are inlined, so no ABI is ever involved.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

#include "mesopart/interactions/granular/contact_law.hpp"

namespace mesopart {
namespace {

// 4 contacts per step of the loop, one AVX2 register (two SSE2 ones) per value. (8 lanes, to
// overlap the law's long chain of square roots and divisions, measured slower: as a GCC vector
// of 8 doubles its selects are lowered lane by lane, and as a pair of vectors it spills.)
inline constexpr int kLanes = 4;
using Lanes = double __attribute__((vector_size(8 * kLanes)));
using LaneMask = decltype(Lanes{} < Lanes{});  // per lane all ones or zero

[[gnu::always_inline]] inline Lanes splat(double s) {
  return Lanes{} + s;
}
[[gnu::always_inline]] inline Lanes load(const double* p) {
  Lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
[[gnu::always_inline]] inline void store(double* p, Lanes v) {
  std::memcpy(p, &v, sizeof v);
}

struct Lanes3 {
  Lanes x, y, z;
};
[[gnu::always_inline]] inline Lanes3 load3(const double* x, const double* y, const double* z,
                                           int l) {
  return {load(x + l), load(y + l), load(z + l)};
}
[[gnu::always_inline]] inline void store3(double* x, double* y, double* z, int l, const Lanes3& v) {
  store(x + l, v.x);
  store(y + l, v.y);
  store(z + l, v.z);
}
[[gnu::always_inline]] inline Lanes3 operator+(const Lanes3& a, const Lanes3& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
[[gnu::always_inline]] inline Lanes3 operator-(const Lanes3& a, const Lanes3& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
[[gnu::always_inline]] inline Lanes3 operator-(const Lanes3& a) {
  return {-a.x, -a.y, -a.z};
}
[[gnu::always_inline]] inline Lanes3 operator*(const Lanes3& a, Lanes s) {
  return {a.x * s, a.y * s, a.z * s};
}
[[gnu::always_inline]] inline Lanes dot(const Lanes3& a, const Lanes3& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
[[gnu::always_inline]] inline Lanes3 cross(const Lanes3& a, const Lanes3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
[[gnu::always_inline]] inline Lanes select(LaneMask m, Lanes a, Lanes b) {
  return m ? a : b;
}
[[gnu::always_inline]] inline Lanes3 select(LaneMask m, const Lanes3& a, const Lanes3& b) {
  return {m ? a.x : b.x, m ? a.y : b.y, m ? a.z : b.z};
}
/// effective(): a or b <= 0 counts as infinite.
[[gnu::always_inline]] inline Lanes effective_lanes(Lanes a, Lanes b) {
  const Lanes zero = splat(0.0);
  const Lanes both = a * b / (a + b);
  return select(a <= zero, b, select(b <= zero, a, both));
}

/// The law constants of lanes l .. l + kLanes - 1 (a member of LawConstants).
template <bool kUniform>
[[gnu::always_inline]] inline Lanes law_lanes(const ContactBatchParams& params,
                                              const ContactBatch& b, int l,
                                              double LawConstants::*member) {
  if constexpr (kUniform) {
    return splat(params.laws[0].*member);
  } else {
    const LawConstants* t = params.laws;
    const std::int32_t* k = b.law + l;
    return Lanes{t[k[0]].*member, t[k[1]].*member, t[k[2]].*member, t[k[3]].*member};
  }
}

/// contact_law.hpp's math policy for kLanes contacts at once.
template <class Sqrt>
struct LanesMath {
  using Num = Lanes;
  using Vec = Lanes3;
  using Mask = LaneMask;
  [[gnu::always_inline]] static Lanes splat(double a) { return ::mesopart::splat(a); }
  [[gnu::always_inline]] static Lanes sqrt(Lanes a) { return Sqrt::apply(a); }
  [[gnu::always_inline]] static Lanes select(LaneMask m, Lanes a, Lanes b) {
    return ::mesopart::select(m, a, b);
  }
  [[gnu::always_inline]] static Lanes3 select(LaneMask m, const Lanes3& a, const Lanes3& b) {
    return ::mesopart::select(m, a, b);
  }
};

template <class Sqrt, NormalModel kNormal, TangentialModel kTangential, bool kUniform>
void evaluate_batch_lanes(const ContactBatchParams& params, ContactBatch& b) {
  using M = LanesMath<Sqrt>;
  const Lanes zero = splat(0.0), one = splat(1.0), half = splat(0.5);
  const Lanes dt = splat(params.dt);
  const bool limit_damping = params.settings.limit_damping;
  const Lanes hooke_kn = splat(params.settings.kn);
  for (int l = 0; l < b.count; l += kLanes) {
    auto law = [&](double LawConstants::*member) __attribute__((always_inline)) {
      return law_lanes<kUniform>(params, b, l, member);
    };
    // Kinematics (GranularPair): n from j to i, contact point c midway through the overlap:
    // c - x_i = -lever_i n, c - x_j = lever_j n.
    const Lanes3 d = load3(b.dx, b.dy, b.dz, l);
    const Lanes r = Sqrt::apply(dot(d, d));
    const Lanes3 n = d * (one / r);
    const Lanes radius_i = load(b.ri + l), radius_j = load(b.rj + l);
    const Lanes delta = radius_i + radius_j - r;
    const Lanes r_star = effective_lanes(radius_i, radius_j);
    const Lanes m_star = effective_lanes(load(b.mi + l), load(b.mj + l));
    const Lanes lever_i = radius_i - half * delta;
    const Lanes lever_j = radius_j - half * delta;
    const Lanes3 spin_i = load3(b.wix, b.wiy, b.wiz, l);
    const Lanes3 spin_j = load3(b.wjx, b.wjy, b.wjz, l);
    const Lanes3 v_rel =
        load3(b.dvx, b.dvy, b.dvz, l) - cross(spin_i * lever_i + spin_j * lever_j, n);
    const Lanes v_n = dot(v_rel, n);
    const Lanes3 v_t = v_rel - n * v_n;

    const contact_law::Normal<M> nt = contact_law::normal<M, kNormal>(
        law, hooke_kn, limit_damping, delta, r_star, m_star, v_n);

    store(b.fn + l, nt.f_n);
    store3(b.nx, b.ny, b.nz, l, n);
    store3(b.vtx, b.vty, b.vtz, l, v_t);
    store(b.lever_i + l, lever_i);
    store(b.lever_j + l, lever_j);
    store(b.delta + l, delta);
    store(b.root + l, nt.root);
    store(b.sqrt_k_m + l, nt.sqrt_k_m);
    store(b.r_star + l, r_star);
    store(b.m_star + l, m_star);
  }
  // Second pass: the tangential law and the outputs. (Two short loops instead of one long one:
  // each iteration's chain of square roots and divisions is half as long, so the CPU overlaps
  // more iterations.)
  for (int l = 0; l < b.count; l += kLanes) {
    auto law = [&](double LawConstants::*member) __attribute__((always_inline)) {
      return law_lanes<kUniform>(params, b, l, member);
    };
    contact_law::Normal<M> nt;
    nt.f_n = load(b.fn + l);
    nt.root = load(b.root + l);
    nt.sqrt_k_m = load(b.sqrt_k_m + l);
    // The stiffness as normal() computed it (the same operation on the same operands).
    if constexpr (kNormal == NormalModel::hooke)
      nt.stiffness = hooke_kn;
    else
      nt.stiffness = law(&LawConstants::two_e_star) * nt.root;
    const Lanes3 n = load3(b.nx, b.ny, b.nz, l);
    const Lanes3 v_t = load3(b.vtx, b.vty, b.vtz, l);
    const Lanes lever_i = load(b.lever_i + l), lever_j = load(b.lever_j + l);
    const Lanes delta = load(b.delta + l);
    const Lanes r_star = load(b.r_star + l), m_star = load(b.m_star + l);

    Lanes3 xi = load3(b.xix, b.xiy, b.xiz, l);
    const contact_law::Tangential<M> tt = contact_law::tangential<M, kNormal, kTangential>(
        law, nt, delta, r_star, m_star, n, v_t, xi, dt);

    store3(b.xix, b.xiy, b.xiz, l, xi);
    store3(b.fx, b.fy, b.fz, l, n * nt.f_n + tt.f_t);
    store3(b.ftx, b.fty, b.ftz, l, tt.f_t);
    store(b.sliding + l, select(tt.sliding, one, zero));
    const Lanes3 n_cross_ft = cross(n, tt.f_t);
    store3(b.tix, b.tiy, b.tiz, l, -(n_cross_ft * lever_i));
    store3(b.tjx, b.tjy, b.tjz, l, -(n_cross_ft * lever_j));
    if (params.energy)
      store(b.energy + l, contact_law::elastic_energy<M, kNormal, kTangential>(
                              law, hooke_kn, delta, nt.root, tt.kt, xi));
  }
}

template <class Sqrt, NormalModel kNormal, TangentialModel kTangential>
void evaluate_batch_law(const ContactBatchParams& params, ContactBatch& b) {
  if (params.uniform_law)
    evaluate_batch_lanes<Sqrt, kNormal, kTangential, true>(params, b);
  else
    evaluate_batch_lanes<Sqrt, kNormal, kTangential, false>(params, b);
}

template <class Sqrt, NormalModel kNormal>
void evaluate_batch_normal(const ContactBatchParams& params, ContactBatch& b) {
  switch (params.settings.tangential) {
    case TangentialModel::none:
      return evaluate_batch_law<Sqrt, kNormal, TangentialModel::none>(params, b);
    case TangentialModel::linear:
      return evaluate_batch_law<Sqrt, kNormal, TangentialModel::linear>(params, b);
    case TangentialModel::mindlin:
      return evaluate_batch_law<Sqrt, kNormal, TangentialModel::mindlin>(params, b);
  }
}

/// The kernel for any law: the law's switches are resolved once per batch.
template <class Sqrt>
void evaluate_batch(const ContactBatchParams& params, ContactBatch& b) {
  switch (params.settings.normal) {
    case NormalModel::hooke:
      return evaluate_batch_normal<Sqrt, NormalModel::hooke>(params, b);
    case NormalModel::hertz:
      return evaluate_batch_normal<Sqrt, NormalModel::hertz>(params, b);
    case NormalModel::hkk:
      return evaluate_batch_normal<Sqrt, NormalModel::hkk>(params, b);
  }
}

}  // namespace
}  // namespace mesopart
