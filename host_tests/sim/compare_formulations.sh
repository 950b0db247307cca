#!/usr/bin/env bash
# Comparison of the five whole-body formulations (issue 7) on the G1 keel-sim scenarios:
# every formulation x {stand, squat, single_leg, single_leg f_min_swing=0, swing_circle,
# swing_circle f_min_swing=0, hand_reach} with the scenario defaults, and per push direction
# (0, 45, ..., 315 deg) the 80 % push plus a bisection on the push fraction (of the LIP bound,
# README "LIP bound") with the predicate "survived" (no fall over the 3 s run).
#
#   host_tests/sim/compare_formulations.sh <keel-sim binary> <out dir>
#
# Bisection: if 80 % survives, the bracket is [0.8, 1.6] x bound (1.6 assumed to fall, not run),
# else [0, 0.8]; PUSH_STEPS halvings (default 3: resolution 0.1 x bound). Nothing is tuned: each
# formulation runs with keel-sim's defaults (push defaults for the pushes).
#
# Environment (all optional):
#   FORMULATIONS  default "weighted hqp wbic wblc momentum"
#   PUSH_DIRS     default "0 45 90 135 180 225 270 315"
#   PUSH_STEPS    default 3
#   QUICK=1       smoke mode: stand 2 s, squat 3 s, single-leg/circle hold 1 s, hand reach 4 s,
#                 pushes at 0 and 90 deg, no bisection, unless PUSH_DIRS / PUSH_STEPS are given
#                 (215 s of one core for all five, the full run 1065 s)
#   REUSE=1       do not rerun a case whose <out>/<formulation>/<tag>.json exists (re-tabulate)
#   PIN           command prefix for every run, default "taskset -c 0" when taskset exists
#
# Output: <out>/<formulation>/<tag>.json (keel-sim's JSON line per run, .err its stderr),
# <out>/summary.txt (the tables: thread CPU time per tick `tick_cpu_us` is the time figure).
# Runs are sequential (one core). Only bash, sed, awk (and taskset if present).
set -uo pipefail
if [ $# -lt 2 ]; then
  echo "usage: $0 <keel-sim binary> <out dir>" >&2
  exit 2
fi
sim="$1"
out="$2"
[ -x "$sim" ] || { echo "$0: $sim is not executable" >&2; exit 2; }
FORMULATIONS="${FORMULATIONS:-weighted hqp wbic wblc momentum}"
QUICK="${QUICK:-0}"
REUSE="${REUSE:-0}"
if [ "$QUICK" = 1 ]; then
  PUSH_DIRS="${PUSH_DIRS:-0 90}"
  PUSH_STEPS="${PUSH_STEPS:-0}"
fi
PUSH_DIRS="${PUSH_DIRS:-0 45 90 135 180 225 270 315}"
PUSH_STEPS="${PUSH_STEPS:-3}"
if [ -z "${PIN+x}" ]; then
  if command -v taskset >/dev/null 2>&1; then PIN="taskset -c 0"; else PIN=""; fi
fi
if [ "$QUICK" = 1 ]; then
  stand_args=(--set duration=2)
  squat_args=(--set duration=3)
  leg_args=(--set hold=1)
else
  stand_args=()
  squat_args=()
  leg_args=()
fi
mkdir -p "$out" || exit 2
summary="$out/summary.txt"
here="$(cd "$(dirname "$0")" && pwd)"
commit="$(git -C "$here" rev-parse --short=12 HEAD 2>/dev/null || echo unknown)"
dirty="$(git -C "$here" status --porcelain --untracked-files=no 2>/dev/null | head -c1)"
t_start=$(date +%s)

# field NAME JSON: a top-level scalar of keel-sim's JSON line (the first occurrence)
field() { sed -n "s/^[^{]*{.*\"$1\":\([^,}]*\).*/\1/p" <<<"$2" | head -1 | tr -d '"'; }
cpu() { sed -n 's/.*"tick_cpu_us":{"median":\([^,]*\),"p99":\([^,]*\),"max":\([^}]*\)}.*/\1 \2 \3/p' <<<"$1"; }
viol() {  # "V/C": V = torque + friction + unilateral + CoP violation ticks, C = clamped ticks
  sed -n 's/.*"violations":{"torque":\([0-9]*\),"friction":\([0-9]*\),"unilateral":\([0-9]*\),"cop":\([0-9]*\),"clamped":\([0-9]*\)}.*/\1 \2 \3 \4 \5/p' \
    <<<"$1" | awk '{print $1+$2+$3+$4 "/" $5}'
}

# run FORMULATION TAG SCENARIO [keel-sim args]: one run, its JSON in $out/FORMULATION/TAG.json
last_json=""
run() {
  local f="$1" tag="$2" scenario="$3"
  shift 3
  mkdir -p "$out/$f"
  local j="$out/$f/$tag.json"
  local rc=0
  if [ "$REUSE" = 1 ] && [ -s "$j" ]; then
    rc=-1  # REUSE=1: the JSON of an earlier run
  else
    # shellcheck disable=SC2086
    $PIN "$sim" --robot g1 --scenario "$scenario" --formulation "$f" "$@" >"$j" 2>"$out/$f/$tag.err"
    rc=$?
  fi
  last_json="$(tail -n1 "$j")"
  if [ $rc -ge 2 ] || [ -z "$last_json" ]; then
    echo "$0: keel-sim failed (rc $rc): --scenario $scenario --formulation $f $*" >&2
    last_json='{"survived":false,"pass":false,"crash":'$rc'}'
    echo "$last_json" >"$j"
  fi
  printf '  %-9s %-22s rc %d  %ss elapsed\n' "$f" "$tag" "$rc" "$(($(date +%s) - t_start))" >&2
}

scenario_rows=""   # fixed-width lines of the scenario table
push_rows=""       # fixed-width lines of the push table
add_scenario_row() {  # add_scenario_row LABEL FORMULATION JSON
  local j="$3" c
  c=($(cpu "$j"))
  local track com
  track="$(field max_track_err_mm "$j")"
  [ -n "$track" ] && track="$(awk -v x="$track" 'BEGIN{printf "%.2f", x}')"
  com="$(field max_com_err_mm "$j")"
  case "$1" in push*) com=- ;; *) com="$(awk -v x="$com" 'BEGIN{printf "%.2f", x}')" ;; esac
  local surv
  surv="$(field survived "$j")"
  if [ "$surv" = true ]; then surv=yes; elif [ -n "$(field crash "$j")" ]; then surv=CRASH; else surv="NO@$(field duration_s "$j")s"; fi
  local pass
  pass="$(field pass "$j")"
  [ "$pass" = true ] && pass=yes || pass=NO
  scenario_rows+="$(printf '%-16s %-9s %-9s %-4s %8s %8.2f %8.2f %8s %8s %6s %8s %8s %8s' "$1" "$2" "$surv" \
    "$pass" "$com" "$(field max_torso_tilt_deg "$j")" "$(field max_foot_slip_mm "$j")" \
    "${track:--}" "$(viol "$j")" "$(field fallback_ticks "$j")" "${c[0]:--}" "${c[1]:--}" "${c[2]:--}")"$'\n'
}

for f in $FORMULATIONS; do
  run "$f" stand stand "${stand_args[@]}"
  add_scenario_row stand "$f" "$last_json"
  run "$f" squat squat "${squat_args[@]}"
  add_scenario_row squat "$f" "$last_json"
  run "$f" single_leg single_leg "${leg_args[@]}"
  add_scenario_row single_leg "$f" "$last_json"
  run "$f" single_leg_f0 single_leg --set f_min_swing=0 "${leg_args[@]}"
  add_scenario_row "single_leg f0" "$f" "$last_json"
  run "$f" swing_circle swing_circle "${leg_args[@]}"
  add_scenario_row swing_circle "$f" "$last_json"
  run "$f" swing_circle_f0 swing_circle --set f_min_swing=0 "${leg_args[@]}"
  add_scenario_row "swing_circle f0" "$f" "$last_json"
  run "$f" hand_reach hand_reach
  add_scenario_row hand_reach "$f" "$last_json"
  for d in $PUSH_DIRS; do
    run "$f" "push_${d}_0.8" push --set dir="$d" --set fraction=0.8
    j80="$last_json"
    add_scenario_row "push@$d 80%" "$f" "$j80"
    bound="$(field lip_bound_Ns "$j80")"
    if [ "$(field survived "$j80")" = true ]; then
      lo=0.8 hi=1.6 hi_run=0 fb="$(field fallback_ticks "$j80")" vi="$(viol "$j80")"
    else
      lo=0 hi=0.8 hi_run=1 fb=- vi=-
    fi
    for ((i = 0; i < PUSH_STEPS; ++i)); do
      mid="$(awk -v a="$lo" -v b="$hi" 'BEGIN{printf "%.4g", 0.5*(a+b)}')"
      run "$f" "push_${d}_$mid" push --set dir="$d" --set fraction="$mid"
      if [ "$(field survived "$last_json")" = true ]; then
        lo="$mid" fb="$(field fallback_ticks "$last_json")" vi="$(viol "$last_json")"
      else
        hi="$mid" hi_run=1
      fi
    done
    # largest survived fraction, the smallest fallen one (* = not run, assumed), fallback ticks
    # and violations in the largest survived run
    push_rows+="$(printf '%-5s %-9s %8.2f %8s %8.2f %8s %-5s %6s %8s' "$d" "$f" "${bound:-0}" "$lo" \
      "$(awk -v a="$lo" -v b="${bound:-0}" 'BEGIN{print a*b}')" "$hi$([ $hi_run = 1 ] || echo '*')" \
      "$([ "$(field pass "$j80")" = true ] && echo yes || echo NO)" "$fb" "$vi")"$'\n'
  done
done

elapsed=$(($(date +%s) - t_start))
{
  echo "compare_formulations.sh: commit $commit${dirty:+ (dirty worktree)}, $(date -u '+%Y-%m-%d %H:%M UTC'),"
  echo "binary $sim, QUICK=$QUICK, REUSE=$REUSE, PUSH_STEPS=$PUSH_STEPS, PIN='$PIN', $(nproc) cores, script ${elapsed} s"
  echo
  echo "cpu_* = thread CPU time of Controller::tick() per tick [us] (tick_cpu_us); v/clamp = ticks with a"
  echo "torque, friction, unilateral or CoP violation / ticks whose torques the inverse-dynamics clamp cut"
  echo "to s·tau_max (torque_clamped); fallbk = ticks with a status other than ok."
  echo "track_mm: squat pelvis height, swing_circle swing-foot circle, hand_reach hands."
  echo "survived NO@t: fell (pelvis < 0.45 m or torso tilt > 0.6 rad) at t."
  echo
  printf '%-16s %-9s %-9s %-4s %8s %8s %8s %8s %8s %6s %8s %8s %8s\n' scenario formul. survived pass com_mm \
    tilt_deg slip_mm track_mm v/clamp fallbk cpu_med cpu_p99 cpu_max
  printf '%s' "$scenario_rows"
  echo
  echo "pushes (0.1 s at the pelvis at t = 1 s, 3 s runs, push defaults): bisection on the fraction of the"
  echo "LIP bound, predicate 'survived'; bracket [0.8, 1.6] if 80 % survives else [0, 0.8], $PUSH_STEPS steps."
  echo "fell_at: smallest fraction that fell (* = bracket end, not run). fb, v/clamp: in the largest survived run."
  printf '%-5s %-9s %8s %8s %8s %8s %-5s %6s %8s\n' dir formul. bound_Ns surv_frac surv_Ns fell_at 80%ok fb v/clamp
  printf '%s' "$push_rows"
} >"$summary"
cat "$summary"
