#!/usr/bin/env python3
"""Sweep the leaf thickness of one hinge of the thesis gripper with the 2-D FEM and plot its
stiffness and strain margin (docs/python.md).

    PYTHONPATH=build/python python3 examples/python/hinge_thickness_sweep.py --out sweep.png

For each thickness: K0 (the FEM's small-angle stiffness) against the thesis's formula
E h t^3 / (12 L), and the leaves' root strain at the 30 deg stroke against the allowable 2 %.
Beam theory says K0 grows as t^3 and the strain as t: the script fits both exponents on a log-log
scale and exits 1 when either is more than 0.1 away.
"""

import argparse
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402

import flexgrip  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--hinge", type=int, default=3, help="hinge id of the thesis gripper (default 3)")
    p.add_argument("--thickness", default="0.6:1.2:7", help="from:to:count in mm (default 0.6:1.2:7)")
    p.add_argument("--out", default="hinge_thickness_sweep.png", help="the figure (PNG)")
    a = p.parse_args()
    lo, hi, n = a.thickness.split(":")
    thickness = np.linspace(float(lo), float(hi), int(n)) * 1e-3  # m

    study = flexgrip.default_study()
    hinge = study.hinge(a.hinge)
    k0, formula, strain, margin = [], [], [], []
    print(f"hinge {a.hinge}: L = {hinge.leaf_length * 1e3:g} mm, h = {hinge.height * 1e3:g} mm")
    print(f"{'t [mm]':>8} {'K0 [N·m/rad]':>14} {'formula':>10} {'root strain at 30°':>19} {'margin':>8}")
    for t in thickness:
        hinge.thickness = t  # edits the study in place
        r = flexgrip.hinge_table(study, hinge=a.hinge).response(a.hinge)
        k0.append(r.k0)
        formula.append(hinge.formula_stiffness(study.material.youngs_modulus))
        strain.append(r.root_strain[-1])  # mesh-converged (the sharp corner's peak is not)
        margin.append(1.0 - strain[-1] / 0.02)
        print(f"{t * 1e3:8.3f} {k0[-1]:14.5g} {formula[-1]:10.5g} {strain[-1]:19.4%} {margin[-1]:8.1%}")

    k_slope = np.polyfit(np.log(thickness), np.log(k0), 1)[0]
    e_slope = np.polyfit(np.log(thickness), np.log(strain), 1)[0]
    print(f"K0 ∝ t^{k_slope:.3f} (beam theory 3), root strain ∝ t^{e_slope:.3f} (beam theory 1)")

    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    left.loglog(thickness * 1e3, k0, "o-", color="#0072B2", label="2-D FEM")
    left.loglog(thickness * 1e3, formula, "--", color="#D55E00", label="E h t³ / (12 L)")
    left.set_xticks(thickness * 1e3, [f"{t * 1e3:g}" for t in thickness])
    left.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    left.yaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
    left.yaxis.set_minor_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
    left.set_xlabel("leaf thickness t [mm]")
    left.set_ylabel("K0 [N·m/rad]")
    left.set_title(f"hinge {a.hinge}: small-angle stiffness")
    left.legend(loc="upper left")
    right.plot(thickness * 1e3, np.array(strain) * 100, "o-", color="#009E73", label="root strain at 30°")
    right.axhline(2.0, color="#CC79A7", linestyle=":", label="allowable 2 %")
    right.set_xlabel("leaf thickness t [mm]")
    right.set_ylabel("max principal strain [%]")
    right.set_title("strain at the stroke")
    right.set_ylim(0, 2.2)
    right.legend(loc="lower right")
    fig.savefig(a.out, dpi=120)
    print(f"wrote {a.out}")

    if abs(k_slope - 3.0) > 0.1 or abs(e_slope - 1.0) > 0.1:
        print("the exponents are not beam theory's", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
