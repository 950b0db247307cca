// Per-point weights of the load-shared tangential regularisation (tasks/regularisation.hpp),
// shared by the formulations that offer it (weighted QP: on f directly; momentum-based: on the
// cone-edge intensities ρ, momentum_policy.hpp).
#pragma once

#include <Eigen/Core>

namespace keel::wbc {

/// w_c = w_t · f̄ / max(f_n,c, f_floor) for every point c in contact (0 for the others), with
/// f_n,c = n_c · f_c from the previous tick's solved forces (out.f, 3·NC, world frame [N]; still
/// last tick's when a policy assembles), n_c = R_WC e_z the unit contact normal in W, and f̄ the
/// mean of max(f_n,c, 0) over the points in contact [N]. f_floor = share_load_floor (≤ 0: 1 N).
/// w_t [1/N²]. False, and the term is to be left out, when the loads are not known: after a
/// fallback tick (out.f is not a solution), before the first solve (out.f is zero: no loaded
/// point), or with no point in contact.
template <typename S, int NC, class Contacts, class Reg, class Output>
bool loadShareWeights(const Contacts& contacts, const Reg& reg, const Output& out, S (&w)[NC],
                      Eigen::Matrix<S, 3, 1> (&n)[NC]) {
  if (out.fallback) return false;
  S fn[NC];
  S sum = S(0);
  int count = 0;
  for (int k = 0; k < NC; ++k) {
    n[k] = contacts.contact[k].params.R_WC.col(2);
    fn[k] = n[k].dot(out.f.template segment<3>(3 * k));
    w[k] = S(0);
    if (!contacts.contact[k].inContact()) continue;
    sum += fn[k] > S(0) ? fn[k] : S(0);
    ++count;
  }
  if (count == 0 || !(sum > S(0))) return false;
  const S mean = sum / S(count);
  const S floor = reg.share_load_floor > S(0) ? reg.share_load_floor : S(1);
  for (int k = 0; k < NC; ++k)
    if (contacts.contact[k].inContact()) w[k] = reg.weight_tangential_share * mean / (fn[k] > floor ? fn[k] : floor);
  return true;
}

}  // namespace keel::wbc
