#!/usr/bin/python3
"""Plot one racsim run: tracking errors, inputs (each part in its own dash
pattern), the parameter estimates as fractions of their true values (the
flexible arm: also the link-side torque and the joint deflections); the title
names the command line's overrides.

usage: /usr/bin/python3 scripts/plot_run.py RUN.h5 [-o RUN.png] [--deg] [--dpi 110]

Every legend sits right of its panel, off the data; units are the file's, shown by
racsim.display ("N*m" as N·m). A part of an input is labelled with its block's name in the
file (input/adaptive_feedback_1: "joint 1: adaptive_feedback_1").

Reads the file with the racsim Python package (python/racsim: racsim.read_run, whose
variables are the HDF5 paths with "__" for "/");
needs Debian's python3-xarray, python3-h5py and python3-matplotlib
(scripts/bootstrap.sh installs them). The file layout: docs/output.md.
"""
import argparse
import sys

import _racsim_path  # noqa: E402,F401 (the racsim package: installed, else the source tree's python/)
import racsim  # noqa: E402
from racsim.display import add_dpi_option, axis_label, column_label, legend_outside  # noqa: E402
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run", help="racsim HDF5 output")
    ap.add_argument("-o", "--output", help="PNG to write (default: RUN with .png)")
    ap.add_argument("--deg", action="store_true", help="errors and deflections in degrees")
    add_dpi_option(ap, 110)
    a = ap.parse_args(argv)
    out = a.output or (a.run[:-3] if a.run.endswith(".h5") else a.run) + ".png"

    def cols2(d):  # 1-DOF runs store vectors; plot them as one column
        return d[:, None] if d.ndim == 1 else d

    ds = racsim.read_run(a.run)
    t = ds["time"].values
    e = cols2(ds["error__e"].values)
    u = cols2(ds["input__u"].values)
    parts = {k.split("__", 1)[1]: cols2(ds[k].values) for k in ds.data_vars
             if k.startswith("input__") and k not in ("input__u", "input__saturated")}
    # The flexible arm: ua = K_nt N^-1 u_ta + uc (actuator units) is drawn apart from the
    # link-side torques u_ta (its blocks), and the deflection v beside them.
    flexible = "uc" in parts
    if flexible:
        flex_parts = {k: parts.pop(k) for k in ("torque_part", "uc")}
        v = ds["plant__v"].values
    # Estimates against their true values: the arm's x_bar, the STR's theta, the MRAC's estimates.
    pairs = (("controller__feedforward__x_bar", "controller__feedforward__x_true"),
             ("controller__str__theta", "controller__str__true"),
             ("controller__mrac__estimates", "controller__mrac__true"))
    est = next(((p, q) for p, q in pairs if p in ds), None)
    has_est = est is not None
    if has_est:
        xb = cols2(ds[est[0]].values)
        xt = cols2(ds[est[1]].values)
        cols = ds[est[0]].attrs.get("columns", [])
    f_units_u = ds["input__u"].attrs.get("units", "N*m")
    e_unit = ds["error__e"].attrs.get("units", "rad")
    status = ds.attrs["status"]
    name = ds.attrs["scenario_name"]
    overrides = ds.attrs.get("overrides", "")
    overrides = [o for o in (overrides.split("\n") if isinstance(overrides, str) else overrides) if o]
    if status == "diverged":
        status += " at t = %.4g s (%s)" % (ds.attrs["diverged_time"], ds.attrs["diverged_reason"])

    scale, unit = (180 / np.pi, "deg") if a.deg and e_unit == "rad" else (1.0, e_unit)
    rows = (3 if has_est else 2) + (2 if flexible else 0)
    fig, ax = plt.subplots(rows, 1, figsize=(11, 3.0 * rows), sharex=True)
    title = "%s — %s" % (name, status)
    if overrides:  # what the command line changed, on a second line
        title += "\n" + ", ".join(overrides)
    fig.suptitle(title, fontsize="medium")

    n = e.shape[1]
    # Many joints: joints 4.. dashed (six colours alone are hard to tell apart). Every legend
    # right of its panel, off the data.
    style = (lambda j: "--" if j >= 3 else "-") if n > 3 else (lambda j: "-")

    def legend(axis, **kw):
        legend_outside(axis, **kw)

    # The parts of an input in the joint's colour, each part its own dash pattern.
    part_styles = [":", "--", "-.", (0, (1, 3)), (0, (5, 2, 1, 2, 1, 2))]

    for j in range(n):
        ax[0].plot(t, scale * e[:, j], ls=style(j), label="e%d" % (j + 1))
    ax[0].set_ylabel(axis_label("tracking error", unit))
    legend(ax[0])
    ax[0].grid(alpha=0.3)

    if flexible:
        for j in range(u.shape[1]):
            line, = ax[1].plot(t, u[:, j], label="joint %d: ua applied" % (j + 1))
            for m, (k, p) in enumerate(flex_parts.items()):
                ax[1].plot(t, p[:, j], ls=part_styles[m % len(part_styles)], color=line.get_color(), alpha=0.8,
                           label="joint %d: %s" % (j + 1, "K_nt N⁻¹ u_ta" if k == "torque_part" else "uc"))
        # The two parts are large and cancel to ua: a symmetric log scale above max |ua| shows
        # all three without clipping any.
        lim = max(np.abs(u).max(), 1e-9)
        ax[1].set_yscale("symlog", linthresh=lim, linscale=3)
        ax[1].set_ylabel(axis_label("actuator input", f_units_u) + "\n(log beyond ±%.3g)" % lim)
        for j in range(u.shape[1]):
            line, = ax[2].plot(t, sum(p[:, j] for p in parts.values()), label="joint %d: u_ta" % (j + 1))
            for m, (k, p) in enumerate(parts.items()):
                ax[2].plot(t, p[:, j], ls=part_styles[m % len(part_styles)], color=line.get_color(), alpha=0.8,
                           label="joint %d: %s" % (j + 1, k))
        ax[2].set_ylabel(axis_label("link-side torque u_ta", f_units_u))
        v_unit = ds["plant__v"].attrs.get("units", "rad")
        v_scale, v_unit = (180 / np.pi, "deg") if a.deg and v_unit == "rad" else (1.0, v_unit)
        for j in range(v.shape[1]):
            ax[3].plot(t, v_scale * v[:, j], label="joint %d: v" % (j + 1))
        ax[3].set_ylabel(axis_label("deflection v", v_unit))
        for k in (1, 2, 3):
            legend(ax[k])
            ax[k].grid(alpha=0.3)
    else:
        many = u.shape[1] > 3  # an arm of many joints: the applied inputs only
        for j in range(u.shape[1]):
            line, = ax[1].plot(t, u[:, j], ls=style(j), label="joint %d: u applied" % (j + 1) if not many else "u%d" % (j + 1))
            for m, (k, p) in enumerate(({} if many else parts).items()):
                ax[1].plot(t, p[:, j], ls=part_styles[m % len(part_styles)], color=line.get_color(), alpha=0.8,
                           label="joint %d: %s" % (j + 1, k))
        ax[1].set_ylabel(axis_label("input", f_units_u))
        legend(ax[1])
        ax[1].grid(alpha=0.3)

    if has_est and xb.shape[1] > 12:
        # Too many estimates to tell apart (a serial arm's base set): how far they are from the truth.
        ea = ax[-1]
        rel = np.linalg.norm(xb - xt, axis=1) / np.maximum(np.linalg.norm(xt, axis=1), 1e-300)
        ea.plot(t, rel, label="|x_bar - x_true| / |x_true| (%d parameters)" % xb.shape[1])
        ea.set_ylabel("relative estimate error")
        ea.set_ylim(bottom=0)
        legend(ea)
        ea.grid(alpha=0.3)
    elif has_est:
        # Estimates in mixed units: each divided by its true value at that instant, so one axis
        # in units of 1 holds them all and 1 is the truth (a true value of 0 cannot be divided
        # by: that estimate is drawn as is, and its legend says so).
        # The axis spans -1..3 (a ratio beyond it is clipped and its legend says so).
        ea = ax[-1]
        top = np.abs(xt).max() if xt.size else 1.0
        clipped = False
        for i in range(xb.shape[1]):
            name_i = column_label(cols[i]) if i < len(cols) and cols[i] else "x%d" % (i + 1)
            truth = xt[:, i]
            ls = ["-", "--", "-.", ":"][i // 10 % 4]
            if np.all(np.abs(truth) > 1e-12 * max(top, 1e-300)):
                ratio = xb[:, i] / truth
                off = np.nanmax(ratio) > 3 or np.nanmin(ratio) < -1
                clipped = clipped or off
                ea.plot(t, ratio, ls=ls, label=name_i + (" (leaves the scale)" if off else ""))
            else:
                ea.plot(t, xb[:, i], ls=":", label=name_i + " (true 0: the estimate itself)")
        ea.axhline(1.0, color="k", lw=0.8, alpha=0.5)
        if clipped:
            ea.set_ylim(-1, 3)
        ea.set_ylabel("estimate / true value")
        legend(ea, ncol=2 if xb.shape[1] > 8 else 1)
        ea.grid(alpha=0.3)

    ax[-1].set_xlabel("time (s)")
    fig.tight_layout()
    fig.savefig(out, dpi=a.dpi, bbox_inches="tight")
    print("wrote", out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
