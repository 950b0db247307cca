// Per-point weights of the load-shared tangential regularisation (tasks/regularisation.hpp),
// shared by the formulations that offer it (weighted QP: on f directly; momentum-based: on the
// cone-edge intensities ρ, momentum_policy.hpp).
#pragma once

#include <Eigen/Core>

namespace keel::wbc {

/// w_c = w_t · f̄ / max(f_n,c, f_floor) for every point c in contact (0 for the others), with
/// f_n,c = n_c · f_c from the previous tick's solved forces f_prev (3·NC, world frame [N]),
/// n_c = R_WC e_z the unit contact normal in W, and f̄ the mean of max(f_n,c, 0) over the points
/// in contact [N]. f_floor = share_load_floor (≤ 0: 1 N). w_t [1/N²].
/// False when the loads are not known (no point in contact, or none loaded); the caller also
/// skips the term after a fallback tick and before its first solve (f_prev is not a solution then).
template <typename S, int NC, class Contacts, class Reg, class VecF>
bool loadShareWeights(const Contacts& contacts, const Reg& reg, const VecF& f_prev, S (&w)[NC],
                      Eigen::Matrix<S, 3, 1> (&n)[NC]) {
  S fn[NC];
  S sum = S(0);
  int count = 0;
  for (int k = 0; k < NC; ++k) {
    n[k] = contacts.contact[k].params.R_WC.col(2);
    fn[k] = n[k].dot(f_prev.template segment<3>(3 * k));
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
