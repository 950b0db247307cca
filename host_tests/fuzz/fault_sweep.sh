#!/usr/bin/env bash
# Magnitude sweep of the keel-sim fault injections (issue 8, README "Where it falls over"):
# G1 stand, 2 s (fault at t = 1 s unless it spans the whole run), one keel-sim run per case,
# one line per case from keel-sim's JSON. Usage: fault_sweep.sh [keel-sim binary] > table.txt
# Each run takes ~4 s of one core; the whole sweep ~3 min. The fault kinds and their knobs are
# documented in host_tests/sim/include/keel_sim/faults.hpp.
set -uo pipefail
sim="${1:-build/host_tests/sim/keel-sim}"
field() { sed -n "s/.*\"$1\":\([^,}]*\).*/\1/p" <<<"$2" | head -1 | tr -d '"'; }
printf '%-13s %-28s %-8s %-5s %8s %8s %8s %7s %8s  %s\n' fault setting survived pass fallbk tilt_deg com_mm slip_mm tau/lim statuses
run() {
  local kind="$1"
  shift
  local out
  out=$("$sim" --robot g1 --scenario stand --set duration=2 --set fault="$kind" "$@" 2>/dev/null)
  local rc=$?
  printf '%-13s %-28s %-8s %-5s %8s %8s %8s %7s %8s  %s (rc %d)\n' "$kind" "$*" \
    "$(field survived "$out")" "$(field pass "$out")" "$(field fallback_ticks "$out")" \
    "$(field max_torso_tilt_deg "$out")" "$(field max_com_err_mm "$out")" "$(field max_foot_slip_mm "$out")" \
    "$(field max_tau_ratio "$out")" "$(field window_statuses "$out")" "$rc"
}
for n in 10 20 50 100 200 400; do run dropout --set fault_ticks=$n; done
for n in 50 100 200 500; do run qp_cap --set fault_ticks=$n; done
for s in 0.5 0.3 0.2 0.1 0.05; do run torque_half --set fault_value=$s; done
for m in 0.3 0.2 0.1 0.05 0.02; do run friction --set fault_value=$m; done
for m in 0.2 0.4 0.6 -0.2 -0.4 -0.6; do run mass --set fault_value=$m; done
for k in 1 3 10 30; do
  run noise_delay --set noise_q=$(awk "BEGIN{print 1e-4*$k}") --set noise_v=$(awk "BEGIN{print 1e-2*$k}")
done
for h in 0.01 0.02 0.05; do
  for n in 50 200; do run contact_loss --set fault_value=$h --set fault_ticks=$n --set fault_force=2000; done
done
for n in 5 50 500; do run nan --set fault_ticks=$n; done
for v in 0.001 0.01 0.1 1; do run quat --set fault_value=$v; done
