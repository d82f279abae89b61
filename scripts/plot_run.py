#!/usr/bin/python3
"""Plot one racsim run: tracking errors, inputs, parameter estimates against
the true values (the flexible arm: also the link-side torque and the joint
deflections).

usage: /usr/bin/python3 scripts/plot_run.py RUN.h5 [-o RUN.png] [--deg]

Needs Debian's python3-h5py and python3-matplotlib (scripts/bootstrap.sh
installs them). The file layout is described in docs/output.md.
"""
import argparse
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def text(attr):
    return attr.decode() if isinstance(attr, bytes) else str(attr)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run", help="racsim HDF5 output")
    ap.add_argument("-o", "--output", help="PNG to write (default: RUN with .png)")
    ap.add_argument("--deg", action="store_true", help="errors in degrees")
    a = ap.parse_args(argv)
    out = a.output or (a.run[:-3] if a.run.endswith(".h5") else a.run) + ".png"

    def cols2(d):  # 1-DOF runs store vectors; plot them as one column
        return d[:, None] if d.ndim == 1 else d

    with h5py.File(a.run, "r") as f:
        t = f["time"][:]
        e = cols2(f["error/e"][:])
        u = cols2(f["input/u"][:])
        parts = {k: cols2(f["input/" + k][:]) for k in f["input"] if k not in ("u", "saturated")}
        # The flexible arm: ua = K_nt N^-1 u_ta + uc (actuator units) is drawn apart from the
        # link-side torques u_ta (its blocks), and the deflection v beside them.
        flexible = "uc" in parts
        if flexible:
            flex_parts = {k: parts.pop(k) for k in ("torque_part", "uc")}
            v = f["plant/v"][:]
        # Estimates against their true values: the arm's x_bar, the STR's theta, the MRAC's estimates.
        pairs = (("controller/feedforward/x_bar", "controller/feedforward/x_true"),
                 ("controller/str/theta", "controller/str/true"),
                 ("controller/mrac/estimates", "controller/mrac/true"))
        est = next(((p, q) for p, q in pairs if p in f), None)
        has_est = est is not None
        if has_est:
            xb = cols2(f[est[0]][:])
            xt = cols2(f[est[1]][:])
            cols = text(f[est[0]].attrs.get("columns", "")).split(", ")
        f_units_u = text(f["input/u"].attrs.get("units", "N*m"))
        e_unit = text(f["error/e"].attrs.get("units", "rad"))
        status = text(f.attrs["status"])
        name = text(f.attrs["scenario_name"])
        if status == "diverged":
            status += " at t = %.4g s (%s)" % (f.attrs["diverged_time"], text(f.attrs["diverged_reason"]))

    scale, unit = (180 / np.pi, "deg") if a.deg and e_unit == "rad" else (1.0, e_unit)
    rows = (3 if has_est else 2) + (2 if flexible else 0)
    fig, ax = plt.subplots(rows, 1, figsize=(9, 3.0 * rows), sharex=True)
    fig.suptitle("%s — %s" % (name, status))

    n = e.shape[1]
    # Many joints: joints 4.. dashed (six colours alone are hard to tell apart), the legends in a
    # row above their panel, off the data.
    style = (lambda j: "--" if j >= 3 else "-") if n > 3 else (lambda j: "-")

    def legend(axis, **kw):
        if n > 3:
            axis.legend(loc="lower right", bbox_to_anchor=(1.0, 1.0), ncol=n, fontsize="small", frameon=False,
                        borderaxespad=0.2)
        else:
            axis.legend(loc="upper right", **kw)

    for j in range(n):
        ax[0].plot(t, scale * e[:, j], ls=style(j), label="e%d" % (j + 1))
    ax[0].set_ylabel("tracking error [%s]" % unit)
    legend(ax[0])
    ax[0].grid(alpha=0.3)

    if flexible:
        for j in range(u.shape[1]):
            line, = ax[1].plot(t, u[:, j], label="ua%d applied" % (j + 1))
            for k, p in flex_parts.items():
                ax[1].plot(t, p[:, j], ls=":", color=line.get_color(), alpha=0.7,
                           label="%s%d" % ("K_nt N^-1 u_ta" if k == "torque_part" else "uc", j + 1))
        ax[1].set_ylabel("actuator input [%s]" % text(f_units_u))
        lim = np.abs(u).max()
        ax[1].set_ylim(-3 * lim, 3 * lim)  # the two parts cancel to ua: keep ua readable
        for j in range(u.shape[1]):
            line, = ax[2].plot(t, sum(p[:, j] for p in parts.values()), label="u_ta%d" % (j + 1))
            for k, p in parts.items():
                ax[2].plot(t, p[:, j], ls=":", color=line.get_color(), alpha=0.7, label="%s%d" % (k, j + 1))
        ax[2].set_ylabel("link-side torque u_ta [N*m]")
        for j in range(v.shape[1]):
            ax[3].plot(t, v[:, j], label="v%d" % (j + 1))
        ax[3].set_ylabel("deflection v [rad]")
        for k in (1, 2, 3):
            ax[k].legend(loc="upper right", fontsize="small", ncol=3)
            ax[k].grid(alpha=0.3)
    else:
        many = u.shape[1] > 3  # an arm of many joints: the applied inputs only
        for j in range(u.shape[1]):
            line, = ax[1].plot(t, u[:, j], ls=style(j), label="u%d applied" % (j + 1) if not many else "u%d" % (j + 1))
            for k, p in ({} if many else parts).items():
                ax[1].plot(t, p[:, j], ls=":", color=line.get_color(), alpha=0.7, label="u%d %s" % (j + 1, k))
        ax[1].set_ylabel("input [%s]" % text(f_units_u))
        legend(ax[1], fontsize="small", ncol=2)
        ax[1].grid(alpha=0.3)

    if has_est and xb.shape[1] > 12:
        # Too many estimates to tell apart (a serial arm's base set): how far they are from the truth.
        ea = ax[-1]
        rel = np.linalg.norm(xb - xt, axis=1) / np.maximum(np.linalg.norm(xt, axis=1), 1e-300)
        ea.plot(t, rel, label="|x_bar - x_true| / |x_true| (%d parameters)" % xb.shape[1])
        ea.set_ylabel("relative estimate error [1]")
        ea.set_ylim(bottom=0)
        ea.legend(loc="upper right", fontsize="small")
        ea.grid(alpha=0.3)
    elif has_est:
        ea = ax[-1]
        for i in range(xb.shape[1]):
            line, = ea.plot(t, xb[:, i], label=cols[i] if i < len(cols) else "x%d" % (i + 1))
            ea.plot(t, xt[:, i], ls="--", color=line.get_color(), alpha=0.6)
        ea.set_ylabel("estimates (—) vs true (- -)")
        if "str" in est[0]:
            ea.set_yscale("symlog", linthresh=1e-5)
        ea.legend(loc="upper right", fontsize="small", ncol=2)
        ea.grid(alpha=0.3)

    ax[-1].set_xlabel("time [s]")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print("wrote", out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
