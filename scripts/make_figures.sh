#!/usr/bin/env bash
# Regenerates every figure of docs/figures from its script and data, and rewrites
# docs/figures/MANIFEST (the sha256 of each figure's inputs and of its PNG; the ctest
# figures_are_current compares them: scripts/figure_manifest.py).
#   scripts/make_figures.sh [GROUP ...]     (after scripts/bootstrap.sh --python; default: all)
# Groups (scripts/figure_manifest.py lists each figure's group, command and inputs):
#   thesis    scripts/reproduce_thesis.sh --figures docs/figures  (racsim runs of scenarios/thesis,
#             the chapter 6 map, 100-seed ensembles; ~10 min on 2 cores)
#   siso      scripts/reproduce_siso.sh --figures docs/figures     (chapter 2; seconds)
#   bounds    plot_sweep.py over the committed docs/bounds/*.csv, and the chapter 3 map (a sweep)
#   analysis  plot_analysis.py over the committed docs/analysis/*.csv
#   design    plot_ablation.py over the committed docs/design/ablate_*.csv
#   six_dof   six_dof_ablation.py over the committed docs/six_dof/ablation.csv, and the PUMA run
#   scale     the 10^5-run chapter 4 sweep of docs/scale.md and its map (~3 min on 2 cores)
#   contact   the contact task's scenarios (scenarios/contact/, docs/contact.md) and plot_contact.py
#             over their runs (seconds); plot_force_bounds.py over docs/bounds/force_Ki_Ke_sensor.csv
#             and ablate_contact.py: the adaptive hybrid law's ablation (11 PUMA runs, ~30 s)
# The long studies (racsim bound, analyze, ablate, the six-joint ablation) are drawn from their
# committed CSVs; the commands that remake those are in docs/bounds.md, analysis.md, design.md
# and six_dof.md. Runs go to build/figures_runs.
set -euo pipefail
cd "$(dirname "$0")/.."
export RACSIM=${RACSIM:-$PWD/build/racsim}
py=/usr/bin/python3
figs=docs/figures
runs=build/figures_runs
all="thesis siso bounds analysis design six_dof scale contact"
groups=${*:-$all}
for g in $groups; do
  case " $all " in *" $g "*) ;; *) echo "make_figures.sh: unknown group $g (expected: $all)" >&2; exit 2 ;; esac
done
[ -x "$RACSIM" ] || { echo "make_figures.sh: no racsim at $RACSIM (build it: cmake --build build --target racsim)" >&2; exit 2; }
mkdir -p "$runs"

thesis() { scripts/reproduce_thesis.sh "$runs/thesis" --figures $figs; }
siso() { scripts/reproduce_siso.sh "$runs/siso" --figures $figs; }
bounds() {
  B=docs/bounds
  # The slope the text of docs/bounds.md quotes: least squares over 6-20 ms (the limit is not
  # monotonic below 6 ms).
  $py scripts/plot_sweep.py --bound $B/P1_ts_ch4_present_P50.csv:sigma-mod $B/P1_ts_ch4_previous_P50.csv:integrator \
      --loglog --fit-range 0.006,0.02 -o $figs/bound_P1_vs_ts.png \
      --title "ch. 4 with noise 5e-4, 20 s: critical P1 against the feedforward period"
  $py scripts/plot_sweep.py --bound $B/K1_ts_pd.csv:PD --loglog -o $figs/bound_K1_vs_ts.png \
      --title "ch. 5 PD, K1 = k I, 10 s: critical k against the feedback period"
  "$RACSIM" sweep scenarios/thesis/ch3_slotine_dual_zero_P5.yaml -q --set duration=5 \
      --grid 'controller.adaptation.P=log(1,40,12)' \
      --grid controller.tasks.feedforward.period=0.002,0.004,0.006,0.008,0.01 -o "$runs/map_ch3.h5"
  $py scripts/plot_sweep.py "$runs/map_ch3.h5" --logx -o $figs/map_ch3_P_vs_ff_period.png \
      --title "ch. 3 Slotine-Li, 5 s: max |e| and divergence over P and feedforward period"
}
analysis() {
  S=docs/analysis
  $py scripts/plot_analysis.py -o $figs/analysis_ch5_pd.png --xlabel "feedback period (ms)" \
    --title "ch. 5 PD, K1 = k I: onset of bursts and runaway" \
    --series "$S/pd_onset.csv:predicted:predicted onset: frozen-time ρ reaches 1" \
    --series "$S/pd_onset.csv:critical:measured onset: max |u| > 2000 N*m" \
    --series "$S/pd_runaway.csv:predicted:predicted: Lyapunov λ* crosses 0" \
    --series "$S/pd_runaway.csv:critical:measured runaway: |e| > π"
  $py scripts/plot_analysis.py -o $figs/analysis_ch4_P1_ts.png \
    --xlabel "feedforward period t_s (ms)" \
    --title "ch. 4 σ-mod (ch4_present_P50, 20 s): critical P1 against t_s" \
    --series "$S/ch4_P1_ts.csv:predicted:predicted, noise-free: λ* crosses 0" \
    --series "$S/ch4_P1_ts.csv:critical:measured, noise-free" \
    --series "$S/ch4_P1_ts_no_events.csv:predicted:predicted, noise-free, no mass step" \
    --series "$S/ch4_P1_ts_no_events.csv:critical:measured, noise-free, no mass step" \
    --series "docs/bounds/P1_ts_ch4_present_P50.csv:critical:measured, noise 5e-4 (docs/bounds.md)"
  $py scripts/plot_analysis.py -o $figs/analysis_flex_kc.png --linear \
    --xlabel "link-side feedback period (ms)" --ylabel "critical joint stiffness Kc (N·m/rad)" \
    --title "ch. 6 case B gains, K_nt from the true Kc, 10 s: the softest joint that holds" \
    --series "$S/flex_kc.csv:predicted:predicted: Lyapunov λ* crosses 0" \
    --series "$S/flex_kc.csv:critical:measured runaway: |e| > π or ‖x̄‖ > 1e4" \
    --none-label 'no Kc in [3, 2000] holds:\nthe delay alone breaks the loop'
}
design() {
  $py scripts/plot_ablation.py docs/design/ablate_ch4.csv -o $figs/ablate_ch4.png \
    --title "ch. 4 present scheme (robust, P1 = 50, P2 = 0.02), two-link arm, noise 5e-4, 200 s" >/dev/null
  $py scripts/plot_ablation.py docs/design/ablate_six_dof.csv -o $figs/ablate_six_dof.png \
    --title "ch. 4 present scheme on the 6-DOF PUMA 560 (puma560_robust.yaml), no noise, 10 s" >/dev/null
}
six_dof() {
  $py scripts/six_dof_ablation.py --plot-only docs/six_dof/ablation.csv -o $figs/six_dof_ablation.png
  "$RACSIM" run scenarios/serial/puma560_slotine_li.yaml -q -o "$runs/puma560_slotine_li.h5"
  $py scripts/plot_run.py "$runs/puma560_slotine_li.h5" --deg -o $figs/puma560_slotine_li.png
}
scale() {  # the sweep of bench/sweep_memory.sh's 10^5 case: P x lambda x P2, 1-s runs
  "$RACSIM" sweep scenarios/thesis/ch4_present_P50.yaml --set duration=1 --set 'expect={}' \
    --grid "controller.adaptation.P=log(1,1000,50)" --grid "controller.lambda=lin(5,40,40)" \
    --grid "controller.adaptation.P2=log(0.001,0.1,50)" -j 2 -q -o "$runs/real_100000.h5"
  $py scripts/plot_sweep.py "$runs/real_100000.h5" -o $figs/atlas_1e5_map.png --logx
}
contact() {  # docs/contact.md, "Scenarios of the contact task": the normal force of each run
  C=scenarios/contact/puma560_hybrid_press_circle
  r="$runs/contact"
  mkdir -p "$r"
  for v in ke1e4 ke1e4_estimate ke1e6 ke1e6_estimate payload; do "$RACSIM" run ${C}_$v.yaml -q -o "$r/$v.h5"; done
  "$RACSIM" run $C.yaml -q -o "$r/ke1e5.h5"
  "$RACSIM" run scenarios/contact/two_link_press_line.yaml -q -o "$r/two_link_press_line.h5"
  (cd "$r" && $py "$OLDPWD/scripts/plot_contact.py" -o "$OLDPWD/$figs/contact_press_circle_stiffness.png" --target 20 --xlim 1.8 6 \
    --panel ke1e4.h5="fixed gains" ke1e4_estimate.h5="stiffness estimate" --panel ke1e5.h5="fixed gains" \
    --panel ke1e6.h5="fixed gains" ke1e6_estimate.h5="stiffness estimate" \
    --panel-title "K_e = 1e4 N/m" --panel-title "K_e = 1e5 N/m" --panel-title "K_e = 1e6 N/m" \
    --ylim 0 50 --ylim 0 50 --ylim 0 250 --title "PUMA 560: 20 N press and 0.1 m circle (z under force control 2-5 s)"
  $py "$OLDPWD/scripts/plot_contact.py" -o "$OLDPWD/$figs/contact_press_circle_payload.png" --target 20 --xlim 1.8 6.5 \
    --panel ke1e5.h5="no payload" payload.h5="2 kg payload on link 6 at 3.5 s" --mark "3.5=payload" \
    --ylim 0 50 --title "PUMA 560, K_e = 1e5 N/m: a payload step in contact"
  $py "$OLDPWD/scripts/plot_contact.py" -o "$OLDPWD/$figs/contact_two_link_press_line.png" --target 20 --xlim 1 6 \
    --panel two_link_press_line.h5="two-link arm" --mark "1.5=force control" --mark "2.5=slide" \
    --mark "5=lift-off" --ylim 0 50 --title "Two-link arm in its plane: 20 N press, 0.2 m slide (K_e = 1e5 N/m)")
  # "Critical force gain": the CSV from scripts/measure_force_bounds.sh
  $py scripts/plot_force_bounds.py docs/bounds/force_Ki_Ke_sensor.csv docs/bounds/force_Kf_Ke_sensor.csv \
    -o $figs/contact_force_Ki_Ke.png >/dev/null
  # "Ablation of the adaptive hybrid law": its table is the script's output
  $py scripts/ablate_contact.py scenarios/contact/puma560_adaptive_hybrid_press.yaml --dir "$runs/contact_ablation" \
    --target 20 --window 2.5 5 --impact 2 2.5 --figure $figs/contact_ablation.png \
    --show full,-stiffness_estimate,-projection,-adaptation --xlim 1.8 6.2
}

for g in $groups; do
  echo "== $g"
  $g
done
$py scripts/figure_manifest.py --write $groups
