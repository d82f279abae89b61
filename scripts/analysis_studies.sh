#!/usr/bin/env bash
# The studies of docs/analysis.md: predicted critical values (racsim bound --predict,
# racsim analyze) beside the measured ones.
#   scripts/analysis_studies.sh [OUTDIR]     (default build/analysis; ~20 minutes on 2 cores)
set -u
cd "$(dirname "$0")/.."
R=build/racsim
T=scenarios/thesis
o=${1:-build/analysis}; mkdir -p "$o"
P="--grid controller.tasks.feedback.period=0.001,0.002,0.004,0.006,0.01"
# 1. Chapter 5 PD, K1 = k I, against the feedback period: the frozen-time onset (predicted) beside
#    the measured onset of bursts (max |u| above 2000 N*m, four times the smooth runs' peak); the
#    Lyapunov prediction beside the measured runaway (|e| > pi).
#    lo = 50: below ~30 the frozen maps are (slowly) unstable too, gravity's, not the delay's.
$R bound $T/ch5_pd.yaml --set 'expect={}' --param controller.feedback.K1 --lo 50 --hi 100000 --log --rtol 0.01 \
  $P --predict frozen --u-max 2000 -q -o $o/pd_onset.csv
$R bound $T/ch5_pd.yaml --set 'expect={}' --param controller.feedback.K1 --lo 20 --hi 100000 --log --rtol 0.01 \
  $P --predict lyapunov -q -o $o/pd_runaway.csv
#    The measured onset by the input's high-frequency power against the stable end's (lo = 50),
#    at ratios 2 to 1000 (one CSV each: pd_onset_hf_R<ratio>.csv; R = 10 is the table's row).
for ratio in 2 3 10 100 1000; do
  $R bound $T/ch5_pd.yaml --set 'expect={}' --param controller.feedback.K1 --lo 50 --hi 100000 --log --rtol 0.01 \
    $P --hf-ratio $ratio -q -o $o/pd_onset_hf_R$ratio.csv
done
# 2. Chapter 3 dual timing: the critical adaptation gain P.
$R bound $T/ch3_slotine_dual_zero_P5.yaml --param controller.adaptation.P --lo 1 --hi 40 --log --rtol 0.01 \
  --predict lyapunov -q -o $o/ch3_P_lyapunov.csv
$R bound $T/ch3_slotine_dual_zero_P5.yaml --param controller.adaptation.P --lo 1 --hi 40 --log --rtol 0.01 \
  --predict frozen --predict-only -q -o $o/ch3_P_frozen.csv
# 3. Chapter 4, critical P1 against the feedforward period t_s, noise-free (the analysis's run),
#    with the mass step and without it.
G="--grid controller.tasks.feedforward.period=0.002,0.004,0.006,0.01,0.014,0.02"
Q="--set noise.q=0 --set noise.qd=0 --set duration=20 --set expect={}"
$R bound $T/ch4_present_P50.yaml $Q --param controller.adaptation.P --lo 1 --hi 5000 --log --rtol 0.02 $G \
  --predict lyapunov -q -o $o/ch4_P1_ts.csv
$R bound $T/ch4_present_P50.yaml $Q --set 'events=[]' --param controller.adaptation.P --lo 1 --hi 5000 --log --rtol 0.02 $G \
  --predict lyapunov -q -o $o/ch4_P1_ts_no_events.csv
# 4. Chapter 6: the whole loop's exponents against the design report's link-held radius.
for s in ch6_case_a ch6_case_b ch6_case_a_tuned ch6_case_b_tuned; do
  $R analyze $T/$s.yaml --json -q -o $o/$s.analysis.h5 > $o/$s.json
done
# 5. The 6-DOF PUMA 560 under Slotine-Li: the whole run, and the critical adaptation gain over 3 s.
$R analyze scenarios/serial/puma560_slotine_li.yaml --json -q -o $o/puma560_slotine_li.analysis.h5 > $o/puma560_slotine_li.json
$R bound scenarios/serial/puma560_slotine_li.yaml --set duration=3 --set 'expect={}' --param controller.adaptation.P \
  --lo 50 --hi 1e6 --log --rtol 0.05 --predict lyapunov -q -o $o/puma_P.csv
$R bound scenarios/serial/puma560_slotine_li.yaml --set duration=3 --set 'expect={}' --param controller.adaptation.P \
  --lo 50 --hi 1e6 --log --rtol 0.05 --predict frozen --predict-only -q -o $o/puma_P_frozen.csv
for ratio in 2 3 10 30 100; do  # the input's high-frequency power: no sharp onset on this arm
  $R bound scenarios/serial/puma560_slotine_li.yaml --set duration=3 --set 'expect={}' --param controller.adaptation.P \
    --lo 50 --hi 1e6 --log --rtol 0.05 --hf-ratio $ratio -q -o $o/puma_P_hf_R$ratio.csv
done
# 6. The chapter 4 scheme on the PUMA: the measured critical P against t_s, and the predictions at
#    t_s = 5 ms (3 s: the normalized P averages the regressor over the 3-s reference).
$R bound scenarios/serial/puma560_robust.yaml --set duration=3 --set 'expect={}' --param controller.adaptation.P \
  --lo 5 --hi 100000 --log --rtol 0.05 --grid controller.tasks.feedforward.period=0.002,0.005,0.01,0.02 \
  -q -o $o/puma_robust_P_ts.csv
for c in lyapunov frozen; do
  $R bound scenarios/serial/puma560_robust.yaml --set duration=3 --set 'expect={}' --param controller.adaptation.P \
    --lo 5 --hi 100000 --log --rtol 0.05 --predict $c -q -o $o/puma_robust_P_$c.csv
done
for ratio in 3 10 100; do
  $R bound scenarios/serial/puma560_robust.yaml --set duration=3 --set 'expect={}' --param controller.adaptation.P \
    --lo 5 --hi 100000 --log --rtol 0.05 --hf-ratio $ratio -q -o $o/puma_robust_P_hf_R$ratio.csv
done
echo "studies in $o"
