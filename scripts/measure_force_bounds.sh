#!/usr/bin/env bash
# The critical force gains of docs/contact.md ("Critical force gain"): racsim bound of
# controller.force.Ki, and of Kf, on the 1-DOF slider (scenarios/contact/slider_force_loop.yaml) against the
# surface's stiffness K_e and the F/T sensor's period, measured (nonlinear runs: unbounded once the
# carriage leaves the wall) and predicted (--predict frozen: the loop's frozen-time spectral radius
# reaches 1, analysis/analyze.h).
#   scripts/measure_force_bounds.sh [OUTDIR]      (default build/bounds; some 5 minutes on 2 cores)
# Each K_e starts the carriage 10 % deeper than its press's equilibrium F_d/K_e (a 2 N step to
# excite the loop) with the controller's outputs held from t = 0 (controller.prestart), so that no
# start-up kick leaves the wall; the joint reference is not read by the force loop (Kp = Kd = 0).
set -eu
cd "$(dirname "$0")/.."
R=${RACSIM:-build/racsim}
o=${1:-build/bounds}; mkdir -p "$o"
Ke=(1e4 3e4 1e5 3e5 1e6)
q=(); for k in "${Ke[@]}"; do q+=("[$(/usr/bin/python3 -c "print(0.1 + 1.1 * 20 / $k)")]"); done
zipK=$(IFS=,; echo "${Ke[*]}"); zipq=$(IFS=,; echo "${q[*]}")
$R bound scenarios/contact/slider_force_loop.yaml --set 'expect={}' --set controller.prestart=true \
  --set limits.e_max=0.01 --losses-max 0 --param controller.force.Ki --lo 1 --hi 2000 --log --rtol 0.01 \
  --zip environment.plane.K_e="$zipK" --zip initial.q="$zipq" \
  --grid ft_sensor.period=0.002,0.004,0.008 --predict frozen -q -o "$o/force_Ki_Ke_sensor.csv"
# The proportional gain Kf beside a small integral gain (Ki = 2 1/s, below every K_e's Ki*).
$R bound scenarios/contact/slider_force_loop.yaml --set 'expect={}' --set controller.prestart=true \
  --set limits.e_max=0.01 --set controller.force.Ki=2 --losses-max 0 --param controller.force.Kf --lo 1e-4 --hi 10 \
  --log --rtol 0.01 --zip environment.plane.K_e="$zipK" --zip initial.q="$zipq" \
  --grid ft_sensor.period=0.002,0.004,0.008 --predict frozen -q -o "$o/force_Kf_Ke_sensor.csv"
echo "bounds in $o/force_Ki_Ke_sensor.csv, $o/force_Kf_Ke_sensor.csv"
