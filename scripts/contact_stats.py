#!/usr/bin/python3
"""Contact figures of a run file (docs/force_control.md): the touch, the impact peak, the mean
normal force and the force error over a window, and the contact losses, from plant/contact_force
(its z column unless --axis), plant/in_contact and time.

    scripts/contact_stats.py run.h5 --target 20 --window 2.5 5 [--static 2.5 3] [--impact 2 2.5]
"""
import argparse

import h5py
import numpy as np


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("file")
    p.add_argument("--target", type=float, required=True, help="the force to hold, N (its magnitude)")
    p.add_argument("--window", type=float, nargs=2, required=True, metavar=("T0", "T1"), help="s")
    p.add_argument("--static", type=float, nargs=2, metavar=("T0", "T1"), help="s: the mean force here")
    p.add_argument("--impact", type=float, nargs=2, metavar=("T0", "T1"), help="s: the peak force here")
    p.add_argument("--axis", type=int, default=2, help="column of plant/contact_force (0 fx .. 2 fz)")
    a = p.parse_args()
    with h5py.File(a.file, "r") as f:
        t = f["time"][:].ravel()
        F = f["plant/contact_force"][:, a.axis]
        c = f["plant/in_contact"][:].ravel()
    w = (t >= a.window[0]) & (t < a.window[1])
    err = F[w] - a.target
    lost = t[1:][(c[:-1] > 0) & (c[1:] == 0)]
    print(f"touch {t[np.argmax(c > 0)]:.3f} s" if (c > 0).any() else "no touch")
    if a.impact:
        m = (t >= a.impact[0]) & (t < a.impact[1])
        print(f"impact peak {F[m].max():.1f} N on [{a.impact[0]}, {a.impact[1]}) s")
    if a.static:
        m = (t >= a.static[0]) & (t < a.static[1])
        print(f"mean force {F[m].mean():.2f} N on [{a.static[0]}, {a.static[1]}) s")
    print(f"force error on [{a.window[0]}, {a.window[1]}) s: RMS {np.sqrt((err ** 2).mean()):.2f} N, "
          f"max {np.abs(err).max():.1f} N; mean force {F[w].mean():.2f} N")
    print(f"contact losses {len(lost)}: {', '.join(f'{x:.3f}' for x in lost[:12])}{' ...' if len(lost) > 12 else ''} s")


if __name__ == "__main__":
    main()
