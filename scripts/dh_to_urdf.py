#!/usr/bin/python3
"""Write a URDF whose dynamics equal a standard-DH table's (SPEC 9).

    /usr/bin/python3 scripts/dh_to_urdf.py SCENARIO.yaml -o ARM.urdf [--name NAME]

SCENARIO.yaml is a racsim scenario with plant.type serial and plant.dh (standard
convention) and plant.links. URDF link i's frame is DH frame i-1 turned by the
joint (Rz(q_i)); the fixed part of row i, Tz(d) Tx(a) Rx(alpha), becomes the
origin of joint i+1, and link i's centre of mass and inertia (given in DH frame
i) are placed in URDF link i's frame by the same transform. Drives (rotor
inertia, gears, friction) have no URDF form: the scenario keeps them.
"""
import argparse
import math
import sys

import numpy as np
import yaml


def rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def rpy_of(R):
    """URDF's roll, pitch, yaw of R = Rz(yaw) Ry(pitch) Rx(roll)."""
    pitch = math.asin(max(-1.0, min(1.0, -R[2, 0])))
    if abs(math.cos(pitch)) > 1e-12:
        return math.atan2(R[2, 1], R[2, 2]), pitch, math.atan2(R[1, 0], R[0, 0])
    return math.atan2(-R[1, 2], R[1, 1]), pitch, 0.0


def fmt(v):
    return " ".join(repr(float(x)) for x in v)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("scenario")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--name", default=None)
    a = ap.parse_args()
    with open(a.scenario) as f:
        s = yaml.safe_load(f)
    p = s["plant"]
    if p.get("convention", "standard") != "standard":
        sys.exit("dh_to_urdf: only the standard DH convention")
    rows, links = p["dh"], p["links"]
    name = a.name or s.get("name", "arm")
    out = [f'<?xml version="1.0"?>',
           f'<!-- Written by scripts/dh_to_urdf.py from {a.scenario}: the same rigid-body dynamics as its DH table. -->',
           f'<robot name="{name}">', '  <link name="base_link"/>']
    prev_origin = (np.zeros(3), np.eye(3))  # the fixed part before joint 1: none
    for i, (row, link) in enumerate(zip(rows, links), start=1):
        d, a_, alpha = row[0], row[1], row[2]
        offset = row[3] if len(row) > 3 else 0.0
        parent = "base_link" if i == 1 else links[i - 2].get("name", f"link{i - 1}")
        lname = link.get("name", f"link{i}")
        xyz, Rprev = prev_origin
        out.append(f'  <joint name="joint{i}" type="continuous">')
        out.append(f'    <parent link="{parent}"/>\n    <child link="{lname}"/>')
        out.append(f'    <origin xyz="{fmt(xyz)}" rpy="{fmt(rpy_of(Rprev @ rz(float(offset))))}"/>')
        out.append('    <axis xyz="0 0 1"/>\n  </joint>')
        # Link i in the frame of DH frame i-1 turned by q_i: its data sit at Tz(d) Tx(a) Rx(alpha).
        R = rx(alpha)
        pP = np.array([a_, 0.0, d])
        c = pP + R @ np.array(link.get("r", [0, 0, 0]), dtype=float)
        I = link.get("I", [0, 0, 0, 0, 0, 0])  # xx, yy, zz, xy, yz, xz about the centre of mass
        out.append(f'  <link name="{lname}">\n    <inertial>')
        out.append(f'      <origin xyz="{fmt(c)}" rpy="{float(alpha)!r} 0.0 0.0"/>')
        out.append(f'      <mass value="{float(link.get("m", 0))!r}"/>')
        out.append(f'      <inertia ixx="{float(I[0])!r}" iyy="{float(I[1])!r}" izz="{float(I[2])!r}" '
                   f'ixy="{float(I[3])!r}" iyz="{float(I[4])!r}" ixz="{float(I[5])!r}"/>')
        out.append('    </inertial>\n  </link>')
        prev_origin = (pP, R)
    out.append('</robot>')
    with open(a.output, "w") as f:
        f.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
