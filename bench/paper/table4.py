#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""The analogue of the paper's Table 4 from bench/paper/run.sh work folders of its four soil
models (MODEL=spheres_2900, spheres_2000, clumps_2900, clumps_2000, the same section and
settings otherwise):

    bench/paper/table4.py WORK_DIR [WORK_DIR ...]

The paper compares each model with the measurement (Table 4: relative errors); we have no
measurement of the paper's bin, so the table compares the models with each other: each one's
bulk density against the paper's, and its steady HP CPR, sweep draught and sensor end
displacement as a ratio to spheres of 2900 kg/m^3. The paper's ratios for the draught follow
from its errors, because every simulated draught exceeded the measured one (section 3.4):
(1 + e_model) / (1 + e_spheres_2900). Its CPR errors have no stated sign, so they are shown as
they are. The paper's finding to check: clumps pile up in front of the tools and raise CPR
and draught; a lower density lowers the draught."""
import os
import sys

import yaml

from summarize import PAPER, passRecord

# Table 4 of the paper (relative errors against the measurement, %) and section 2.9's bulk densities
TABLE4 = {
    "spheres_2900": {"hp_cpr": 7.2, "draught": 94.6, "vp": 7.7, "trajectory": 5.2, "bulk": 1402.0},
    "spheres_2000": {"hp_cpr": 21.2, "draught": 31.8, "vp": 8.7, "trajectory": 7.6, "bulk": 1009.0},
    "clumps_2900": {"hp_cpr": 26.2, "draught": 210.9, "vp": 13.2, "trajectory": 34.3, "bulk": 1129.0},
    "clumps_2000": {"hp_cpr": 18.1, "draught": 99.8, "vp": 55.2, "trajectory": 29.9, "bulk": 785.0},
}
REFERENCE = "spheres_2900"


def model_of(work):
    path = os.path.join(work, "config", "model.yaml")
    if not os.path.exists(path):
        return REFERENCE  # a work folder written before MODEL existed
    with open(path) as f:
        return yaml.safe_load(f)["model"]


def figures(work):
    out = {"work": os.path.basename(os.path.normpath(work))}
    for tool in ("hp", "sweep"):
        record = passRecord(work, tool)
        if record is None:
            continue
        path, data, x, meta, (lo, hi, steady, _) = record
        out[tool] = steady
        out[tool + "_window"] = (lo, hi)
        out[tool + "_blown"] = "blow_up_time_s" in meta
        out["bulk"] = meta.get("bulk_density_kg_per_m3", float("nan"))
        out["spheres"] = meta.get("spheres", 0)
        out["bodies"] = meta.get("bodies", float("nan"))
        out["coordination"] = meta.get("coordination_number", float("nan"))
        if tool == "hp" and "sensor_x_m" in data and not out["hp_blown"]:
            out["sensor_ahead_mm"] = (data["sensor_x_m"][-1] - data["sensor_x_m"][0]) * 1e3
    return out


def ratio(a, b):
    return a / b if a == a and b == b and b else float("nan")


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    runs = {}
    for work in sys.argv[1:]:
        model = model_of(work)
        if model in runs:
            sys.exit(f"table4: two work folders of model {model}: {runs[model]['work']} and {work}")
        runs[model] = figures(work)
    if REFERENCE not in runs:
        sys.exit(f"table4: the ratios need the {REFERENCE} work folder")
    ref = runs[REFERENCE]
    header = ["", *[m for m in TABLE4 if m in runs]]
    rows = []

    def row(label, fmt):
        rows.append([label, *[fmt(m, runs[m]) for m in header[1:]]])

    area = PAPER["hp_cone_area_m2"]
    row("bodies (spheres)", lambda m, r: f"{r.get('bodies', float('nan')):.0f} ({r.get('spheres', 0):.0f})")
    row("coordination number", lambda m, r: f"{r.get('coordination', float('nan')):.2f}")
    row("bulk density [kg/m^3] (paper)", lambda m, r: f"{r.get('bulk', float('nan')):.0f} ({TABLE4[m]['bulk']:.0f})")
    row("  ours / paper's", lambda m, r: f"{ratio(r.get('bulk', float('nan')), TABLE4[m]['bulk']):.2f}")
    row("HP CPR steady [kPa]", lambda m, r: f"{r.get('hp', float('nan')) / area / 1e3:.0f}" + (" (blow-up)" if r.get("hp_blown") else ""))
    row("  ratio to spheres 2900", lambda m, r: f"{ratio(r.get('hp', float('nan')), ref.get('hp', float('nan'))):.2f}")
    row("  paper: CPR error vs measured [%]", lambda m, r: f"{TABLE4[m]['hp_cpr']:.1f}")
    row("sweep draught steady [N]", lambda m, r: f"{r.get('sweep', float('nan')):.0f}" + (" (blow-up)" if r.get("sweep_blown") else ""))
    row("  ratio to spheres 2900", lambda m, r: f"{ratio(r.get('sweep', float('nan')), ref.get('sweep', float('nan'))):.2f}")
    row("  paper's ratio (1+e)/(1+e_ref)",
        lambda m, r: f"{(1 + TABLE4[m]['draught'] / 100) / (1 + TABLE4[REFERENCE]['draught'] / 100):.2f}")
    if any("sensor_ahead_mm" in r for r in runs.values()):
        row("sensor ahead [mm]", lambda m, r: f"{r.get('sensor_ahead_mm', float('nan')):.0f}")
        row("  paper: trajectory deviation [%]", lambda m, r: f"{TABLE4[m]['trajectory']:.1f}")
    row("paper: VP correlation error [%]", lambda m, r: f"{TABLE4[m]['vp']:.1f} (VP not run here)")
    w = [max(len(str(r[k])) for r in rows + [header]) for k in range(len(header))]
    for r in [header] + rows:
        print("  ".join(f"{str(c):{w[k]}}" for k, c in enumerate(r)))
    hp_lo, hp_hi = ref.get("hp_window", (float("nan"),) * 2)
    print(f"windows: the steady mean over 0.2-0.65 of the travel in the box (HP x {hp_lo:.2f}-{hp_hi:.2f} m); "
          f"work folders: {', '.join(r['work'] for r in runs.values())}")


if __name__ == "__main__":
    main()
