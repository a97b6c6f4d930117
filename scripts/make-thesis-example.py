#!/usr/bin/env python3
"""Writes examples/thesis.toml (the embedded default study with its linkage as a [mechanism] and
its sensors named) and examples/gauges.toml (the same with 28 strain-gauge candidates). Run from
the repository root after building (build/app/flexgrip)."""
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
reconstruction = {"proximal_contact_angle", "distal_contact_angle", "pivot_above_contact", "surface_offset", "distal_lever",
                  "opening_stroke", "palm_offset"}
header, in_sensors = True, False
for line in config.split("\n"):
    if header:
        if line.startswith("#"):
            continue
        header = False
    if line.startswith("link_lengths") or line.startswith("# L3 crank arm of the coupler"):
        continue
    # the built-in reconstruction's choices: a [mechanism] gives the geometry itself
    if line.split(" = ")[0] in reconstruction or line.startswith("# The reconstruction's choices") or line.startswith(
            "# calibrate` can fit them"):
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

# examples/gauges.toml: the same gripper with two strain gauges per hinge as sensor candidates
hinges = re.findall(r'\[\[mechanism\.hinges\]\]\nname = "([^"]*)"', text)
gauges = []
for h in hinges:
    for k in (1, 2):
        # a right-finger hinge's gauges are the mirror images of the left one's: the other leaf, the other face
        gauges.append((f"{h} gauge {k}", h, 3 - k, -1) if h.startswith("right") else (f"{h} gauge {k}", h, k, 1))
mech = "\n".join(f'[[mechanism.sensors]]\nname = "{n}"\nkind = "strain_gauge"\nof = "{h}"\nleaf = {l}\nposition = 0.15\nside = {s}\n'
                 for n, h, l, s in gauges)
cands = "\n".join(f'[[sensors]]\nname = "{n}"\nkind = "strain_gauge"\nnoise = 2e-5           # 20 µε: a foil gauge on a printed leaf\n'
                  for n, *_ in gauges)
g = text.rstrip() + """

# Strain gauges: two per hinge, 15 % of a leaf from its root, one on each leaf of the profile.
# leaf and side are in the hinge's own frame (x = the bisector turned −90°); a right-finger
# hinge's gauges (leaf 2, side −1 and leaf 1, side −1) are the mirror images of the left one's.
""" + mech
i = g.index("[confidence]")
g = g[:i] + "# The gauges as candidates beside the ten of thesis Fig. 2.\n" + cands + "\n" + g[i:]
g = re.sub(r"^# flexgrip example: the thesis gripper.*?\n\n", """# flexgrip example: the thesis gripper with strain-gauge candidates on the leaves of every hinge
# (two per hinge, 28 in all) beside the ten sensors of thesis Fig. 2, and the sensor selection
# choosing among the 38. Everything else is examples/thesis.toml. Each gauge reads the strain the
# hinge's 2-D FEM gives at its point as a function of the hinge's rotation and axial load;
# tests/reduction checks that reading against the FEM's own strain over the stroke.
# Regenerate it with scripts/make-thesis-example.py.

""", g, flags=re.S)
g = g.replace('name = "thesis gripper"', 'name = "thesis gripper with strain gauges"')
g = re.sub(r"\[selection\]\n(.*?)\n\n", lambda m: """[selection]
max_subset_size = 2      # every pair of the 38 (704 subsets), then greedy on from the best pair
greedy_size = 5
greedy_start = "best"
rank_direction = "y"
best_sensors = ["left actuation link", "left coupler", "palm force"]

""", g, flags=re.S)
g = re.sub(r"\[monte_carlo\]\n(.*?)(\n\n|\Z)", lambda m: "[monte_carlo]\nsamples = 1000\nseed = 1\n\n", g, count=1, flags=re.S)
with open("examples/gauges.toml", "w") as f:
    f.write(g)
