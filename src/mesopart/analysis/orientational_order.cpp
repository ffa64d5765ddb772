#include "mesopart/analysis/orientational_order.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <numbers>

#include "mesopart/bodies/shape.hpp"
#include "mesopart/core/error.hpp"

namespace mesopart {
namespace {

constexpr const char* kWhere = "analysis/orientational_order";

void check_axis(int body_axis) {
  if (body_axis < 0 || body_axis > 2)
    throw Error(fmt::format("body axis {} is not 0, 1 or 2", body_axis), kWhere,
                "use 0 for the body x axis, 1 for y, 2 for z (rods: their long axis)");
}

/// Column k of R(q): body axis k in the space frame, for the normalised q.
Vec3 body_axis_in_space(const Quat& q, int k) {
  const Mat3 r = to_rotation_matrix(normalised(q));
  return {r(0, k), r(1, k), r(2, k)};
}

/// The symmetric fourth-rank tensor T_abcd = (1/M) sum u_a u_b u_c u_d, stored full (81 entries,
/// index 27 a + 9 b + 3 c + d) because the contractions below are then plain loops.
using Tensor4 = std::array<double, 81>;

/// g(n) = T_abcd n_a n_b n_c n_d, its gradient 4 T_abcd n_b n_c n_d and Hessian 12 T_abcd n_c n_d.
struct QuarticAt {
  double value = 0.0;
  Vec3 gradient;
  Mat3 hessian;
};

QuarticAt evaluate(const Tensor4& t, const Vec3& n) {
  QuarticAt out;
  std::array<double, 9> nn{};
  for (int c = 0; c < 3; ++c)
    for (int d = 0; d < 3; ++d) nn[3 * c + d] = n[c] * n[d];
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      double tnn = 0.0;  // T_abcd n_c n_d
      for (int cd = 0; cd < 9; ++cd) tnn += t[27 * a + 9 * b + cd] * nn[cd];
      out.hessian(a, b) = 12.0 * tnn;
      out.gradient[a] += 4.0 * tnn * n[b];
    }
  out.value = 0.25 * dot(out.gradient, n);
  return out;
}

/// Safeguarded Riemannian Newton steps on the unit sphere, to polish a point the (linearly
/// converging) power steps left near a maximum; a step is kept only if g does not decrease.
Vec3 newton_polish(const Tensor4& t, Vec3 n, int steps) {
  QuarticAt at = evaluate(t, n);
  for (int step = 0; step < steps; ++step) {
    // Tangent basis (t1, t2) at n, from the Cartesian axis least aligned with n.
    const Vec3 e = std::abs(n.x) <= std::abs(n.y) && std::abs(n.x) <= std::abs(n.z)
                       ? Vec3{1, 0, 0}
                       : (std::abs(n.y) <= std::abs(n.z) ? Vec3{0, 1, 0} : Vec3{0, 0, 1});
    Vec3 t1 = cross(n, e);
    t1 /= norm(t1);
    const Vec3 t2 = cross(n, t1);
    const double r1 = dot(t1, at.gradient), r2 = dot(t2, at.gradient);
    const double radial = dot(n, at.gradient);
    const double h11 = dot(t1, mat_vec(at.hessian, t1)) - radial;
    const double h12 = dot(t1, mat_vec(at.hessian, t2));
    const double h22 = dot(t2, mat_vec(at.hessian, t2)) - radial;
    const double det = h11 * h22 - h12 * h12;
    if (!(h11 < 0.0 && det > 0.0)) break;  // not at a local maximum's basin: leave it
    const double s1 = -(h22 * r1 - h12 * r2) / det, s2 = -(h11 * r2 - h12 * r1) / det;
    Vec3 trial = n + s1 * t1 + s2 * t2;
    trial /= norm(trial);
    const QuarticAt trial_at = evaluate(t, trial);
    if (!(trial_at.value >= at.value)) break;
    const bool converged = std::abs(s1) + std::abs(s2) < 1e-15;
    n = trial;
    at = trial_at;
    if (converged) break;
  }
  return n;
}

}  // namespace

NematicOrder nematic_order(const std::vector<Vec3>& axes) {
  if (axes.empty()) throw Error("nematic order of no axes", kWhere, "pass at least one axis");
  Mat3 second_moment;  // sum u u^T
  for (std::size_t i = 0; i < axes.size(); ++i) {
    const double length = norm(axes[i]);
    if (!(length > 0.0) || !std::isfinite(length))
      throw Error(fmt::format("axis {} has length {}, so no direction", i, length), kWhere,
                  "pass non-zero, finite axes");
    const Vec3 u = axes[i] / length;
    second_moment.add_outer(u, u);
  }
  NematicOrder out;
  out.q_tensor = second_moment * (1.5 / static_cast<double>(axes.size()));
  for (int d = 0; d < 3; ++d) out.q_tensor(d, d) -= 0.5;
  Mat3 vectors;
  const Vec3 values = symmetric_eigen(out.q_tensor, vectors);
  int largest = 0;
  for (int k = 1; k < 3; ++k)
    if (values[k] > values[largest]) largest = k;
  out.s2 = values[largest];
  const Vec3 director{vectors(0, largest), vectors(1, largest), vectors(2, largest)};
  out.director = director / norm(director);
  return out;
}

NematicOrder nematic_order(const std::vector<Quat>& orientations, int body_axis) {
  check_axis(body_axis);
  std::vector<Vec3> axes;
  axes.reserve(orientations.size());
  for (const Quat& q : orientations) {
    if (!(norm(q) > 0.0)) throw Error("zero quaternion has no orientation", kWhere);
    axes.push_back(body_axis_in_space(q, body_axis));
  }
  return nematic_order(axes);
}

CubaticOrder cubatic_order_and_direction(const std::vector<Quat>& orientations) {
  if (orientations.empty())
    throw Error("cubatic order of no orientations", kWhere, "pass at least one orientation");
  Tensor4 t{};
  std::vector<Vec3> body_axes;  // of the first few bodies, as starting directions
  for (std::size_t i = 0; i < orientations.size(); ++i) {
    if (!(norm(orientations[i]) > 0.0))
      throw Error(fmt::format("orientation {} is the zero quaternion", i), kWhere);
    const Mat3 r = to_rotation_matrix(normalised(orientations[i]));
    for (int k = 0; k < 3; ++k) {
      const Vec3 u{r(0, k), r(1, k), r(2, k)};
      if (i < 8) body_axes.push_back(u);
      std::array<double, 9> uu{};
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) uu[3 * a + b] = u[a] * u[b];
      for (int ab = 0; ab < 9; ++ab)
        for (int cd = 0; cd < 9; ++cd) t[9 * ab + cd] += uu[ab] * uu[cd];
    }
  }
  for (double& v : t) v /= static_cast<double>(orientations.size());  // sum_k gives 3 per body

  // Starts: body axes first, then a Fibonacci set on the upper half sphere (g(n) = g(-n)).
  std::vector<Vec3> starts = body_axes;
  constexpr int kFibonacci = 256;
  const double golden_angle = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int j = 0; j < kFibonacci; ++j) {
    const double z = 1.0 - (j + 0.5) / kFibonacci;
    const double rho = std::sqrt(1.0 - z * z);
    starts.push_back({rho * std::cos(golden_angle * j), rho * std::sin(golden_angle * j), z});
  }

  constexpr int kPowerSteps = 200;
  Vec3 best_n = starts.front();
  double best_g = -1.0;
  for (Vec3 n : starts) {
    for (int step = 0; step < kPowerSteps; ++step) {
      const Vec3 grad = evaluate(t, n).gradient;
      const double length = norm(grad);
      if (!(length > 0.0)) break;
      const Vec3 next = grad / length;
      const bool converged = norm2(next - n) < 1e-28;
      n = next;
      if (converged) break;
    }
    const double g = evaluate(t, n).value;
    if (g > best_g) {  // strict: ties keep the earlier start, so the result is reproducible
      best_g = g;
      best_n = n;
    }
  }
  best_n = newton_polish(t, best_n, 20);
  best_g = evaluate(t, best_n).value;
  // (1/14) sum_k (35 c^4 - 30 c^2 + 3) with sum_k c^2 = 1 is (35 sum_k c^4 - 21) / 14.
  return {2.5 * best_g - 1.5, best_n};
}

double cubatic_order(const std::vector<Quat>& orientations) {
  return cubatic_order_and_direction(orientations).p4;
}

double orientation_autocorrelation(const std::vector<Quat>& q0, const std::vector<Quat>& qt,
                                   int body_axis, int legendre_order) {
  check_axis(body_axis);
  if (legendre_order != 1 && legendre_order != 2)
    throw Error(fmt::format("Legendre order {} is not 1 or 2", legendre_order), kWhere);
  if (q0.size() != qt.size())
    throw Error(fmt::format("{} orientations at time 0 but {} at time t", q0.size(), qt.size()),
                kWhere, "pass the same bodies, in the same order, at both times");
  if (q0.empty()) throw Error("autocorrelation of no orientations", kWhere);
  double sum = 0.0;
  for (std::size_t i = 0; i < q0.size(); ++i) {
    const double c =
        dot(body_axis_in_space(q0[i], body_axis), body_axis_in_space(qt[i], body_axis));
    sum += legendre_order == 1 ? c : 1.5 * c * c - 0.5;
  }
  return sum / static_cast<double>(q0.size());
}

}  // namespace mesopart
