#!/usr/bin/env bash
# The measurements of docs/bounds.md: critical values by bisection (racsim bound).
#   scripts/measure_bounds.sh [OUTDIR]      (default build/bounds; a few minutes on 2 cores)
set -u
cd "$(dirname "$0")/.."
R=build/racsim
T=scenarios/thesis
o=${1:-build/bounds}; mkdir -p "$o"
# 1. critical P1 of the ch. 4 schemes against the feedforward (adaptation) period, 20 s with noise
for s in ch4_present_P50 ch4_previous_P50; do
  $R bound $T/$s.yaml --set duration=20 --param controller.adaptation.P --lo 1 --hi 5000 --log --rtol 0.02 \
    --grid controller.tasks.feedforward.period=0.002,0.004,0.006,0.01,0.014,0.02 -q -o $o/P1_ts_$s.csv
done
# 2. PD gain limit against the feedback period (ch. 5), and at 2 ms with noise
$R bound $T/ch5_pd.yaml --set 'expect={}' --param controller.feedback.K1 --lo 10 --hi 100000 --log --rtol 0.02 \
  --grid controller.tasks.feedback.period=0.001,0.002,0.004,0.006,0.01 -q -o $o/K1_ts_pd.csv
$R bound $T/ch5_pd_noise.yaml --set 'expect={}' --param controller.feedback.K1 --lo 10 --hi 100000 --log --rtol 0.02 -q -o $o/K1_pd_noise.csv
# 3. largest sensor noise (q and q' together) each scheme tolerates
for s in ch3_slotine_single_zero ch3_two_norm_single_zero_unitgain ch4_present_P50 ch4_previous_P50 ch5_pd ch5_present; do
  extra=""; case $s in ch4*) extra="--set duration=20";; esac
  $R bound $T/$s.yaml $extra --set 'expect={}' --param noise.q --param noise.qd --lo 1e-6 --hi 1 --log --rtol 0.05 -q -o $o/noise_$s.csv
done
# 4. largest joint-1 trajectory frequency each scheme tolerates
for s in ch3_slotine_single_zero ch3_two_norm_single_zero_unitgain ch4_present_P50 ch4_previous_P50 ch5_pd ch5_present; do
  extra=""; case $s in ch4*) extra="--set duration=20";; esac
  $R bound $T/$s.yaml $extra --set 'expect={}' --param trajectory.0.cos.0.omega --lo 0.5 --hi 200 --log --rtol 0.05 -q -o $o/omega_$s.csv
done
echo "bounds in $o"
