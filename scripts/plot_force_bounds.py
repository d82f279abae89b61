#!/usr/bin/python3
"""The critical force-integral gain against the surface's stiffness and the F/T sensor's period
(docs/contact.md, "Critical force gain"), from scripts/measure_force_bounds.sh's CSV:

    /usr/bin/python3 scripts/plot_force_bounds.py docs/bounds/force_Ki_Ke_sensor.csv -o FIG.png

One colour per sensor period: the measured critical gain (racsim bound: markers and a solid line)
and the predicted one (--predict frozen: the loop's frozen-time spectral radius reaches 1; a dashed
line). Where the sensor samples with the controller, the closed form of analysis/force_loop.h too
(black dots), computed here independently: the slider's m = 2 kg, b = 20 N*s/m (slider.urdf), B_e =
0, the controller's period and delay of scenarios/contact/slider_force_loop.yaml (2 ms, 1 sample).
"""
import argparse
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import _racsim_path  # noqa: E402,F401
from racsim.display import add_dpi_option  # noqa: E402
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

M, B, T, DELAY = 2.0, 20.0, 0.002, 1  # the slider's carriage and its controller (the scenario's)


def closed_form(K_e, Ki=None, m=M, b=B, T=T, d=DELAY):
    """The critical gain of the loop with P(z) = z^-d G(z), G the zero-order hold of
    K_e/(m s^2 + b s + K_e), and Q(z) = (T/2)(z+1)/(z-1) P(z), at the least gain over the phase
    crossovers below the Nyquist frequency: Ki* of Ki Q (Ki=None), or Kf* beside a fixed Ki, of
    Kf P/(1 + Ki Q)."""
    A = np.array([[0.0, 1.0], [-K_e / m, -b / m]])
    lam, V = np.linalg.eig(A)
    Phi = (V @ np.diag(np.exp(lam * T)) @ np.linalg.inv(V)).real
    Gam = np.linalg.solve(A, (Phi - np.eye(2)) @ np.array([0.0, 1.0 / m]))

    def loop(w):  # on the unit circle; G(z) = C (zI - Phi)^-1 Gam, C = [K_e, 0], by the adjugate
        z = np.exp(1j * w * T)
        det = (z - Phi[0, 0]) * (z - Phi[1, 1]) - Phi[0, 1] * Phi[1, 0]
        P = z ** (-d) * K_e * ((z - Phi[1, 1]) * Gam[0] + Phi[0, 1] * Gam[1]) / det
        Q = (T / 2) * (z + 1) / (z - 1) * P
        return Q if Ki is None else P / (1 + Ki * Q)

    w = np.pi / T * np.logspace(-6, 0, 200000) * (1 - 1e-9)
    U = np.unwrap(np.angle(loop(w)))
    band = np.floor((U + np.pi) / (2 * np.pi))
    best = np.inf
    for i in np.nonzero(np.diff(band))[0]:  # each crossing of an odd multiple of pi, refined
        lo, hi = w[i], w[i + 1]
        target = max(band[i], band[i + 1]) * 2 * np.pi - np.pi
        falling = band[i + 1] < band[i]
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            ph = np.angle(loop(mid))
            ph += 2 * np.pi * np.round((U[i] - ph) / (2 * np.pi))  # onto the branch at w[i]
            if (ph > target) == falling:
                lo = mid
            else:
                hi = mid
        best = min(best, 1 / abs(loop(0.5 * (lo + hi))))
    return best


def panel(ax, rows, key, fixed_Ki, ylabel):
    periods = sorted({float(r["ft_sensor.period"]) for r in rows})
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    markers = "osD^v"
    num = lambda s: float(s) if s not in ("", None) else np.nan  # noqa: E731
    out = []
    for k, P in enumerate(periods):
        sel = sorted((r for r in rows if float(r["ft_sensor.period"]) == P), key=lambda r: float(r["environment.plane.K_e"]))
        Ke = np.array([float(r["environment.plane.K_e"]) for r in sel])
        c = colours[k % len(colours)]
        meas, pred = [num(r["critical"]) for r in sel], [num(r["predicted"]) for r in sel]
        ax.plot(Ke, meas, "-", marker=markers[k % 5], color=c, label="sensor every %g ms: measured (runs)" % (1e3 * P))
        ax.plot(Ke, pred, "--", color=c, lw=1.6, label="sensor every %g ms: predicted (frozen ρ = 1)" % (1e3 * P))
        cf = [closed_form(x, fixed_Ki) for x in Ke] if abs(P - T) < 1e-12 else [np.nan] * len(Ke)
        if abs(P - T) < 1e-12:
            ax.plot(Ke, cf, "k:", marker=".", ms=9, lw=1.2, label="closed form, sensor with the controller")
        out += [(key, 1e3 * P, x, mv, pv, cv) for x, mv, pv, cv in zip(Ke, meas, pred, cf)]
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("surface stiffness K_e [N/m]")
    ax.set_ylabel(ylabel)
    ax.grid(True, which="both", alpha=0.3)
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("ki_csv", help="the bound of controller.force.Ki")
    ap.add_argument("kf_csv", nargs="?", help="the bound of controller.force.Kf (at Ki = --kf-ki)")
    ap.add_argument("--kf-ki", type=float, default=2.0, help="the Ki (1/s) of the Kf bound (default 2)")
    ap.add_argument("-o", "--output", required=True)
    add_dpi_option(ap)
    a = ap.parse_args(argv)
    n = 2 if a.kf_csv else 1
    fig, axes = plt.subplots(1, n, figsize=(6.4 * n, 4.8), squeeze=False)
    table = panel(axes[0][0], list(csv.DictReader(open(a.ki_csv))), "Ki", None,
                  "critical integral force gain Ki [1/s]")
    axes[0][0].set_title("integral gain Ki (Kf = 0)", fontsize=10)
    axes[0][0].legend(fontsize=7)
    if a.kf_csv:
        table += panel(axes[0][1], list(csv.DictReader(open(a.kf_csv))), "Kf", a.kf_ki,
                       "critical proportional force gain Kf [1]")
        axes[0][1].set_title("proportional gain Kf (Ki = %g 1/s)" % a.kf_ki, fontsize=10)
    fig.suptitle("1-DOF slider, m = 2 kg, b = 20 N·s/m, controller at 2 ms, its output one sample late", fontsize=11)
    fig.tight_layout()
    fig.savefig(a.output, dpi=a.dpi)
    for key, P, Ke, meas, pred, cf in table:
        print("%s  period %g ms  K_e %8.0e  measured %9.4g  predicted %9.4g  closed form %9.4g" % (key, P, Ke, meas, pred, cf))


if __name__ == "__main__":
    main()
