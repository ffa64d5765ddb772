// The contact law (contact_model.hpp says what it is) written once, as templates over the
// number type: one contact with doubles (contact_force(), ScalarMath in contact_model.cpp) or
// four contacts in the lanes of a vector (the batch kernel, contact_batch_kernel.hpp). Both
// instantiate these definitions, so they perform the same IEEE operations in the same order
// and give the same bits.
//
// A math policy M supplies:
//   M::Num, M::Vec, M::Mask   a number, a 3-vector of them, and what `Num < Num` gives;
//   M::splat(double)          a constant as Num;
//   M::sqrt(Num);
//   M::select(Mask, a, b)     per lane a where the mask is set, else b (Num and Vec);
// and its Vec has +, -, * Num, and dot(Vec, Vec) found by argument-dependent lookup.
// `law(&LawConstants::member)` gives a law constant as Num (per contact in the batch: the
// kernel gathers only the members a law reads).
//
// Include this only where the policy is defined: the AVX2 kernel includes it after its
// `#pragma GCC target("avx2")` so that these templates compile for AVX2 there (a template
// takes the target of the point where it is defined), and nothing else of it may be included
// before that pragma in that file (contact_batch_kernel.hpp explains why).
#pragma once

namespace mesopart::contact_law {

/// The normal force and what the tangential law reuses of it.
template <class M>
struct Normal {
  typename M::Num f_n;        ///< normal force on i along n (> 0 repulsive)
  typename M::Num stiffness;  ///< elastic d f_n / d delta (hooke k_n; Hertz S_n = 2 E* a)
  typename M::Num root;       ///< a = sqrt(R* delta) (Hertz laws; 0 for hooke)
  typename M::Num sqrt_k_m;   ///< sqrt(stiffness m*), the damping scale (0 for hkk)
};

template <class M, NormalModel kNormal, class Law>
[[gnu::always_inline]] inline Normal<M> normal(const Law& law, typename M::Num hooke_kn,
                                               bool limit_damping, typename M::Num delta,
                                               typename M::Num r_star, typename M::Num m_star,
                                               typename M::Num v_n) {
  using Num = typename M::Num;
  const Num zero = M::splat(0.0);
  Normal<M> out{zero, zero, zero, zero};
  if constexpr (kNormal == NormalModel::hooke) {
    out.stiffness = hooke_kn;
    out.sqrt_k_m = M::sqrt(hooke_kn * m_star);
    out.f_n = hooke_kn * delta - law(&LawConstants::normal_damping) * out.sqrt_k_m * v_n;
  } else {
    out.root = M::sqrt(r_star * delta);
    out.stiffness = law(&LawConstants::two_e_star) * out.root;
    const Num elastic = law(&LawConstants::four_thirds_e_star) * out.root;
    if constexpr (kNormal == NormalModel::hertz) {
      out.sqrt_k_m = M::sqrt(out.stiffness * m_star);
      out.f_n = elastic * delta - law(&LawConstants::normal_damping) * out.sqrt_k_m * v_n;
    } else {  // hkk: (4/3) E* sqrt(R*) (delta^1.5 + 1.5 A sqrt(delta) d delta/dt)
      out.f_n = elastic * (delta - law(&LawConstants::hkk_one_and_half_a) * v_n);
    }
  }
  if (limit_damping) out.f_n = M::select(out.f_n < zero, zero, out.f_n);
  return out;
}

/// The tangential force.
template <class M>
struct Tangential {
  typename M::Vec f_t;       ///< on i
  typename M::Num kt;        ///< the spring's stiffness this step (0 without a tangential law)
  typename M::Mask sliding;  ///< set where the contact slides
};

/// The tangential law: `xi` holds the spring's elastic elongation after the last step on entry
/// and the updated one on exit. `normal` is normal()'s result for this contact.
template <class M, NormalModel kNormal, TangentialModel kTangential, class Law>
[[gnu::always_inline]] inline Tangential<M> tangential(
    const Law& law, const Normal<M>& normal, typename M::Num delta, typename M::Num r_star,
    typename M::Num m_star, const typename M::Vec& n, const typename M::Vec& v_t,
    typename M::Vec& xi, typename M::Num dt) {
  using Num = typename M::Num;
  using Vec = typename M::Vec;
  const Num zero = M::splat(0.0);
  const Vec zero_vec = v_t * zero;
  Tangential<M> out{zero_vec, zero, zero < zero};
  if constexpr (kTangential == TangentialModel::none) {
    xi = zero_vec;
    return out;
  } else {
    // Rotate the history into the current tangent plane, keeping its length (the contact
    // turned; the spring did not stretch).
    const Num len2 = dot(xi, xi);
    const Vec projected = xi - n * dot(xi, n);
    const Num p2 = dot(projected, projected);
    const Vec rotated = M::select(p2 > zero, projected * M::sqrt(len2 / p2), zero_vec);
    xi = M::select(len2 > zero, rotated, xi);
    xi = xi + v_t * dt;

    // sqrt(k_t m*) = sqrt(k_n m*) sqrt(k_t / k_n) where the ratio is a constant of the law
    // (mindlin on Hertz: 8 G* a / (2 E* a) = 4 G*/E*), so the damping costs no square root.
    Num kt, gamma_t;
    if constexpr (kTangential == TangentialModel::mindlin) {
      const Num a = kNormal == NormalModel::hooke ? M::sqrt(r_star * delta) : normal.root;
      kt = law(&LawConstants::kt_factor) * a;
      const Num sqrt_kt_m = kNormal == NormalModel::hooke
                                ? M::sqrt(kt * m_star)
                                : normal.sqrt_k_m * law(&LawConstants::sqrt_kt_over_kn);
      gamma_t = law(&LawConstants::tangential_damping) * sqrt_kt_m;
    } else {  // linear
      kt = law(&LawConstants::kt_factor) * normal.stiffness;
      gamma_t = law(&LawConstants::tangential_damping) *
                (normal.sqrt_k_m * law(&LawConstants::sqrt_kt_over_kn));
    }
    const Vec trial = xi * (-kt) - v_t * gamma_t;
    // Coulomb: above mu_s f_n the contact slides at mu_k f_n along the trial force, and the
    // spring alone carries that force (xi = -f_t / k_t: no damping force is stored in it).
    const Num trial_norm = M::sqrt(dot(trial, trial));
    const Num fn_pos = M::select(normal.f_n < zero, zero, normal.f_n);
    const auto sliding = trial_norm > law(&LawConstants::mu_s) * fn_pos;
    const Vec f_slide = M::select(trial_norm > zero,
                                  trial * (law(&LawConstants::mu_k) * fn_pos / trial_norm), zero_vec);
    const Vec xi_slide = M::select(kt > zero, f_slide * (M::splat(-1.0) / kt), zero_vec);
    out.f_t = M::select(sliding, f_slide, trial);
    xi = M::select(sliding, xi_slide, xi);
    out.kt = kt;
    out.sliding = sliding;
    return out;
  }
}

/// The elastic energy of the contact: the normal spring plus the tangential spring with this
/// step's k_t and xi.
template <class M, NormalModel kNormal, TangentialModel kTangential, class Law>
[[gnu::always_inline]] inline typename M::Num elastic_energy(const Law& law,
                                                             typename M::Num hooke_kn,
                                                             typename M::Num delta,
                                                             typename M::Num root,
                                                             typename M::Num kt,
                                                             const typename M::Vec& xi) {
  using Num = typename M::Num;
  const Num half = M::splat(0.5);
  Num e = kNormal == NormalModel::hooke
              ? half * hooke_kn * delta * delta
              : law(&LawConstants::eight_fifteenths_e_star) * root * delta * delta;
  if constexpr (kTangential != TangentialModel::none) e = e + half * kt * dot(xi, xi);
  return e;
}

}  // namespace mesopart::contact_law
