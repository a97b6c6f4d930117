#!/usr/bin/env python3
"""Writes examples/thesis.toml: the embedded default study with its linkage as a [mechanism]
and its sensors named. Run from the repository root after building (build/app/flexgrip)."""
import re
import subprocess
import sys

exe = sys.argv[1] if len(sys.argv) > 1 else "build/app/flexgrip"
config = subprocess.run([exe, "config"], capture_output=True, text=True, check=True).stdout
mechanism = subprocess.run([exe, "prbm", "--print-mechanism"], capture_output=True, text=True, check=True).stdout
names = {1: "slider position", 2: "left actuation link", 3: "right actuation link", 4: "left base", 5: "left distal joint",
         6: "right base", 7: "right distal joint", 8: "left coupler", 9: "right coupler", 10: "palm force"}
out = ["""# flexgrip example: the thesis gripper (the embedded default) written as a general planar gripper.
# The same study as `flexgrip config`, with its linkage spelled out as a [mechanism] (from
# `flexgrip prbm --print-mechanism`) and its sensors named. tests/examples checks that it gives the
# embedded default's results: hinge stiffness, f̄ and every BLM matrix, the sensor tables and the
# control optima, to 1e-9 relative. Regenerate it with scripts/make-thesis-example.py.
"""]
header, in_sensors = True, False
for line in config.split("\n"):
    if header:
        if line.startswith("#"):
            continue
        header = False
    if line.startswith("link_lengths") or line.startswith("# L3 crank arm of the coupler"):
        continue
    if line.startswith("# Gripper PRBM (docs/gripper-model.md): link lengths"):
        out.append("# Gripper PRBM (docs/gripper-model.md); the linkage is the [mechanism] below.")
        continue
    if line.startswith("dataset = "):
        out.append('dataset = "regenerated"   # the matrices of this [mechanism] (the default uses Appendix C for its own design)')
        continue
    m = re.match(r"id = (\d+)$", line)
    if m and in_sensors:
        k = int(m.group(1))
        out.append(f'name = "{names[k]}"   # thesis Fig. 2 sensor {k}')
        continue
    if line.startswith("[[sensors]]"):
        in_sensors = True
    elif line.startswith("["):
        in_sensors = False
    out.append(line)
text = "\n".join(out).rstrip() + "\n\n" + "\n".join(l for l in mechanism.split("\n") if not l.startswith("# Paste it"))
with open("examples/thesis.toml", "w") as f:
    f.write(text)
