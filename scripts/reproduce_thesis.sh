#!/usr/bin/env bash
# Runs every thesis case in scenarios/thesis/ and draws the figures of docs/thesis.md.
#   scripts/reproduce_thesis.sh [OUTDIR] [--figures DIR]     # after scripts/bootstrap.sh
# Runs go to OUTDIR (default build/thesis_runs), the figures to OUTDIR/figures: the committed
# docs/figures are left alone unless asked (--figures docs/figures; scripts/make_figures.sh
# does that, and records them in docs/figures/MANIFEST).
set -euo pipefail
cd "$(dirname "$0")/.."
racsim=${RACSIM:-build/racsim}
runs=build/thesis_runs
figs=
while [ $# -gt 0 ]; do
  case "$1" in
    --figures) figs=$2; shift 2 ;;
    --figures=*) figs=${1#--figures=}; shift ;;
    -h|--help) sed -n 2,6p "$0"; exit 0 ;;
    -*) echo "reproduce_thesis.sh: unknown option $1 (expected [OUTDIR] [--figures DIR])" >&2; exit 2 ;;
    *) runs=$1; shift ;;
  esac
done
figs=${figs:-$runs/figures}
py=/usr/bin/python3
mkdir -p "$runs" "$figs"

echo "== runs"
for f in scenarios/thesis/*.yaml; do
  n=$(basename "$f" .yaml)
  printf '%-36s ' "$n"
  "$racsim" run "$f" -o "$runs/$n.h5" | cut -c1-100
done

cmp() { "$py" scripts/plot_compare.py "$@"; }
r() { echo "$runs/$1.h5:$2:$3"; }

echo "== figures"
# Chapter 3: Slotine-Li (dashed) against the present scheme (solid), Figures 3.7-3.10.
for x0 in zero true; do
  fig_single=$([ $x0 = zero ] && echo 3.7 || echo 3.8)
  fig_dual=$([ $x0 = zero ] && echo 3.9 || echo 3.10)
  cmp "$(r ch3_slotine_single_$x0 'Slotine-Li' --)" \
      "$(r ch3_two_norm_single_${x0}_unitgain 'present, unit-gain F_check' -)" \
      --deg -o $figs/ch3_single_$x0.png --title "ch. 3 single timing (2 ms), x_bar(0) = $x0 (Fig. $fig_single)"
  cmp "$(r ch3_slotine_single_$x0 'Slotine-Li' --)" \
      "$(r ch3_two_norm_single_$x0 'present, literal F_check, thesis gains' -)" \
      --deg --tmax 0.1 -o $figs/ch3_single_${x0}_literal.png --title "ch. 3 present scheme, literal F_check"
  cmp "$(r ch3_slotine_dual_$x0 'Slotine-Li, P = 40, thesis' -)" \
      "$(r ch3_slotine_dual_${x0}_P5 'Slotine-Li, P = 5, search' --)" \
      --deg -o $figs/ch3_dual_$x0.png --title "ch. 3 dual timing (2/10 ms), x_bar(0) = $x0 (Fig. $fig_dual)"
  cmp "$(r ch3_slotine_dual_${x0}_P5 'Slotine-Li, P = 5' --)" \
      "$(r ch3_two_norm_dual_${x0}_P5_rhofb 'present, P = 5, rho M y at 2 ms, unit-gain F_check' -)" \
      --deg -o $figs/ch3_dual_present_$x0.png --title "ch. 3 dual timing, x_bar(0) = $x0: the reading where the claim holds"
done
# Chapter 4: previous against present, thesis gains and searched gains.
cmp "$(r ch4_previous 'previous, P1 = 100, thesis' --)" "$(r ch4_present 'present, P1 = 800, thesis' -)" \
    --signal controller/feedforward/x_bar --norm --logy --tmax 2 -o $figs/ch4_thesis_gains_xbar.png \
    --title "ch. 4 with noise, thesis gains: |x_bar|"
cmp "$(r ch4_previous_P50 'integrator law, P1 = 50' --)" "$(r ch4_present_P50 'sigma-mod, P1 = 50, P2 = 0.02' -)" \
    "$(r ch4_improved_abs 'deadzone 4.4.19' :)" "$(r ch4_improved_pos 'deadzone 4.4.20' -.)" \
    --signal controller/feedforward/x_bar --norm --ylim 0,30 -o $figs/ch4_searched_xbar.png \
    --title "ch. 4 with noise, P1 = 50, 200 s: |x_bar|"
cmp "$(r ch4_present_P50 'sigma-mod' -)" "$(r ch4_improved_abs 'deadzone 4.4.19' :)" \
    --deg --tmax 20 -o $figs/ch4_searched_errors.png --title "ch. 4 with noise, P1 = 50: tracking errors (Fig. 4.7-4.8)"
# Chapter 5: PD (dashed) against the present scheme (solid), Figures 5.3-5.6.
cmp "$(r ch5_pd 'PD' --)" "$(r ch5_present 'present' -)" --deg -o $figs/ch5_errors.png \
    --title "ch. 5 without noise: tracking errors (Fig. 5.3-5.4)"
cmp "$(r ch5_pd_noise 'PD' -)" "$(r ch5_present_noise 'present' -)" --signal input/u -o $figs/ch5_noise_inputs.png \
    --title "ch. 5 with noise 5e-4: inputs (Fig. 5.5-5.6)"
# Chapter 6: the flexible-joint arm. Thesis gains (diverge), the searched gains for both stiffnesses
# (Fig. 6.6-6.9), the 200-s case B run (Fig. 6.10), and a stability map of the searched case A.
cmp "$(r ch6_case_a 'case A, Kc = 100, thesis gains' -)" "$(r ch6_case_b 'case B, Kc = 10, thesis gains' --)" \
    --deg --ylim=-20,20 -o $figs/ch6_thesis_gains.png --title "ch. 6 with the thesis's gains: tracking errors (diverge at 0.1 s)"
cmp "$(r ch6_case_a_tuned 'case A, Kc = 100' -)" "$(r ch6_case_b_tuned 'case B, Kc = 10' --)" \
    --deg -o $figs/ch6_tuned_errors.png --title "ch. 6, searched gains, delays kept: tracking errors (Fig. 6.6-6.9)"
for n in ch6_case_a_tuned ch6_case_b_tuned ch6_case_b_long; do
  "$py" scripts/plot_run.py "$runs/$n.h5" --deg -o $figs/$n.png
done
cmp "$(r ch6_case_b_long 'case B, 200 s' -)" --signal controller/feedforward/x_bar --norm \
    -o $figs/ch6_long_xbar.png --title "ch. 6 case B, 200 s: |x_bar| (no drift; Fig. 6.10)"
"$racsim" sweep scenarios/thesis/ch6_case_a_tuned.yaml -q --grid 'controller.flexibility.Kcv=lin(100,500,9)' \
    --grid 'controller.lambda=lin(6,26,11)' -o "$runs/map_ch6.h5"
"$py" scripts/plot_sweep.py "$runs/map_ch6.h5" --x controller.flexibility.Kcv --y controller.lambda \
    -o $figs/map_ch6_Kcv_lambda.png --title "ch. 6 case A, searched gains: max |e| over K_cv and lambda"
"$py" scripts/plot_sweep.py "$runs/map_ch6.h5" --x controller.flexibility.Kcv --y controller.lambda --metric saturated \
    -o $figs/map_ch6_Kcv_lambda_saturated.png --title "ch. 6 case A: fraction of the time the input is clipped"
# The noisy claims over 100 seeds (docs/thesis.md, "Noisy claims over seeds"): table on stdout, figure.
"$py" scripts/thesis_ensembles.py --racsim "$racsim" --seeds 100 --extra --runs "$runs/ensembles" \
    -o $figs/thesis_ensembles.png
echo "done: $figs"
