#!/usr/bin/env bash
# Runs the chapter 2 scenarios and draws the figures of docs/siso.md.
#   scripts/reproduce_siso.sh [OUTDIR] [--figures DIR]     (after scripts/bootstrap.sh)
# Runs go to OUTDIR (default build/siso_runs), the figures to OUTDIR/figures: the committed
# docs/figures are left alone unless asked (--figures docs/figures: scripts/make_figures.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
runs=build/siso_runs figs= py=/usr/bin/python3
racsim=${RACSIM:-build/racsim}
while [ $# -gt 0 ]; do
  case "$1" in
    --figures) figs=$2; shift 2 ;;
    --figures=*) figs=${1#--figures=}; shift ;;
    -h|--help) sed -n 2,5p "$0"; exit 0 ;;
    -*) echo "reproduce_siso.sh: unknown option $1 (expected [OUTDIR] [--figures DIR])" >&2; exit 2 ;;
    *) runs=$1; shift ;;
  esac
done
figs=${figs:-$runs/figures}
mkdir -p "$runs" "$figs"
for d in acceleration auxiliary; do
  "$racsim" run scenarios/thesis/ch2_mrac_$d.yaml -o $runs/mrac_$d.h5
  $py scripts/plot_run.py $runs/mrac_$d.h5 -o $figs/ch2_mrac_$d.png
done
$py scripts/plot_compare.py "$runs/mrac_acceleration.h5:design (i), acceleration measured" \
    "$runs/mrac_auxiliary.h5:design (ii), no acceleration:--" --signal error/e --norm --logy \
    -o $figs/ch2_mrac_errors.png --title "ch. 2 MRAC: |model-following error|"
for lam in 0 1e-9 1e-8; do
  "$racsim" run scenarios/thesis/ch2_str.yaml --set controller.str.lambda=$lam --set 'expect={}' -o $runs/str_$lam.h5
done
$py scripts/plot_run.py $runs/str_1e-9.h5 -o $figs/ch2_str.png
$py scripts/plot_compare.py "$runs/str_0.h5:lambda = 0" "$runs/str_1e-9.h5:lambda = 1e-9:--" "$runs/str_1e-8.h5:lambda = 1e-8::" \
    --signal error/e --tmax 8 -o $figs/ch2_str_lambda.png --title "ch. 2 STR: tracking error against the input weight"
# Closed-loop poles (2.2.24) of the true ZOH model against lambda.
$py - "$figs/ch2_str_poles.png" "${DPI:-100}" <<'PY'
import sys
import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
m, d, k, T = 1.0, 0.5, 2.0, 0.01
A = np.array([[0, 1], [-k / m, -d / m]]); B = np.array([0, 1 / m])
w, V = np.linalg.eig(A)
Phi = (V @ np.diag(np.exp(w * T)) @ np.linalg.inv(V)).real
Gam = np.linalg.solve(A, (Phi - np.eye(2)) @ B)
a1, a2, a3 = np.trace(Phi), -np.linalg.det(Phi), Gam[0]
a4 = (Phi @ Gam)[0] - a1 * a3
lams = np.logspace(-12, -4, 400)
fig, ax = plt.subplots(figsize=(6, 6))
th = np.linspace(0, 2 * np.pi, 400)
ax.plot(np.cos(th), np.sin(th), "k:", lw=0.8)
for lam in lams:
    r = np.roots([a3 + lam / a3, a4 - lam * a1 / a3, -lam * a2 / a3])
    ax.plot(r.real, r.imag, ".", color=plt.cm.viridis((np.log10(lam) + 12) / 8), ms=3)
ax.plot([-a4 / a3], [0], "rx", ms=10, label="zero of b (λ = 0)")
ax.plot(np.roots([1, -a1, -a2]).real, np.roots([1, -a1, -a2]).imag, "k+", ms=12, label="plant poles (λ → ∞)")
# The legend below the axes, off the poles.
ax.set_aspect("equal"); ax.grid(alpha=0.3)
ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=2, fontsize="small", frameon=False)
sm = plt.cm.ScalarMappable(cmap="viridis", norm=matplotlib.colors.Normalize(-12, -4))
fig.colorbar(sm, ax=ax, label="log₁₀ λ (λ in m²/N²)", shrink=0.8)
ax.set_xlabel("Re z"); ax.set_ylabel("Im z")  # z: a pure number
ax.set_title("STR closed-loop poles (2.2.24) against λ\nm = 1 kg, d = 0.5 N·s/m, k = 2 N/m, T = 10 ms", fontsize="medium")
fig.tight_layout(); fig.savefig(sys.argv[1], dpi=float(sys.argv[2]), bbox_inches="tight"); print("wrote", sys.argv[1])
PY
echo "done: $figs"
