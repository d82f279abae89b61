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


def closed_form_ki(K_e, m=M, b=B, T=T, d=DELAY):
    """Ki* = min 1/|L(e^{jwT})| over the phase crossovers of L/Ki = (T/2)(z+1)/(z-1) z^-d G(z), G the
    zero-order hold of K_e/(m s^2 + b s + K_e), below the Nyquist frequency."""
    A = np.array([[0.0, 1.0], [-K_e / m, -b / m]])
    lam, V = np.linalg.eig(A)
    Phi = (V @ np.diag(np.exp(lam * T)) @ np.linalg.inv(V)).real
    Gam = np.linalg.solve(A, (Phi - np.eye(2)) @ np.array([0.0, 1.0 / m]))

    def loop(w):  # L/Ki on the unit circle; G(z) = C (zI - Phi)^-1 Gam, C = [K_e, 0], by the adjugate
        z = np.exp(1j * w * T)
        det = (z - Phi[0, 0]) * (z - Phi[1, 1]) - Phi[0, 1] * Phi[1, 0]
        G = K_e * ((z - Phi[1, 1]) * Gam[0] + Phi[0, 1] * Gam[1]) / det
        return (T / 2) * (z + 1) / (z - 1) * z ** (-d) * G

    w = np.pi / T * np.logspace(-6, 0, 200000) * (1 - 1e-9)
    L = loop(w)
    U = np.unwrap(np.angle(L))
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


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv")
    ap.add_argument("-o", "--output", required=True)
    add_dpi_option(ap)
    a = ap.parse_args(argv)
    rows = list(csv.DictReader(open(a.csv)))
    periods = sorted({float(r["ft_sensor.period"]) for r in rows})
    fig, ax = plt.subplots(figsize=(7.0, 4.6))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    markers = "osD^v"
    num = lambda s: float(s) if s not in ("", None) else np.nan  # noqa: E731
    for k, P in enumerate(periods):
        sel = sorted((r for r in rows if float(r["ft_sensor.period"]) == P), key=lambda r: float(r["environment.plane.K_e"]))
        Ke = np.array([float(r["environment.plane.K_e"]) for r in sel])
        c = colours[k % len(colours)]
        ax.plot(Ke, [num(r["critical"]) for r in sel], "-", marker=markers[k % 5], color=c,
                label="sensor every %g ms: measured (runs)" % (1e3 * P))
        ax.plot(Ke, [num(r["predicted"]) for r in sel], "--", color=c, lw=1.6,
                label="sensor every %g ms: predicted (frozen ρ = 1)" % (1e3 * P))
        if abs(P - T) < 1e-12:
            ax.plot(Ke, [closed_form_ki(x) for x in Ke], "k:", marker=".", ms=9, lw=1.2,
                    label="closed form, sensor with the controller")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("surface stiffness K_e [N/m]")
    ax.set_ylabel("critical integral force gain Ki [1/s]")
    ax.set_title("1-DOF slider, m = 2 kg, b = 20 N·s/m, controller at 2 ms, one sample late", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(a.output, dpi=a.dpi)
    for P in periods:
        for r in sorted((r for r in rows if float(r["ft_sensor.period"]) == P), key=lambda r: float(r["environment.plane.K_e"])):
            Ke = float(r["environment.plane.K_e"])
            cf = closed_form_ki(Ke) if abs(P - T) < 1e-12 else np.nan
            print("period %g ms  K_e %8.0e  measured %8.3f  predicted %8.3f  closed form %8.3f" %
                  (1e3 * P, Ke, num(r["critical"]), num(r["predicted"]), cf))


if __name__ == "__main__":
    main()
