#!/usr/bin/env python3
"""Writes tests/fem/data/hinge_pins.json: K0, the ±20° curve, K(±1 N) and the in-plane support stiffness
of the 2-D hinge table (7 hinges, default options) and of a 3-D hinge (hinge 1 on a 5×4×2 mesh),
as a given flexgrip binary computes them. tests/fem/test_hinge_pins.cpp holds later solvers to
these numbers at 1e-8, so that a speed-up cannot move a converged result unnoticed.

The committed pins were made by commit 24b7054 (before issue 17's solver changes) with the 2-D
profile's leaf 2 meshed as leaf 1's mirror image, i.e. today's meshes solved by yesterday's
solver. Regenerate only for a deliberate change of the meshes or the model, and say why:
    python3 scripts/make-hinge-pins.py path/to/flexgrip "what built it"
"""
import json
import subprocess
import sys

exe = sys.argv[1] if len(sys.argv) > 1 else "build/app/flexgrip"
label = sys.argv[2] if len(sys.argv) > 2 else exe


def table(*args):
    out = subprocess.run([exe, "--quiet", "--json", "hinges", *args], capture_output=True, text=True, check=True).stdout
    pins = []
    for h in json.loads(out)["hinges"]:
        pins.append({
            "id": h["id"],
            "small_angle_stiffness": h["small_angle_stiffness"],
            "curve": [[c["angle"], c["moment"], c["tangent_stiffness"], c["centre_shift"], c["max_principal_strain"]] for c in h["curve"]],
            "axial": [[a["load"], a["stiffness"]] for a in h["axial"]],
            "support": [[s["angle"], s["matrix"]] for s in h["support_stiffness"]],
        })
    return pins


pins = {
    "made_by": label,
    "columns": "curve: angle rad, moment N*m, tangent N*m/rad, centre shift m, max principal strain; axial: N, N*m/rad",
    "2d": table(),
    "3d": table("--model", "3d", "--hinge", "1", "--along-3d", "5", "--across-3d", "4", "--layers", "2"),
}
with open("tests/fem/data/hinge_pins.json", "w") as f:
    json.dump(pins, f, indent=1)
    f.write("\n")
