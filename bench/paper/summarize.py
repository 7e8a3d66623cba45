#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Prints the table of bench/paper/run.sh from the run records in WORK_DIR (TOOL.run.yaml,
TOOL.cost.txt) beside the paper's DEM observations (spheres, 2900 kg/m^3) and the targets of
issue 14, and writes figures in the style of the paper's Figs 10, 14 and 16 to WORK_DIR/figures.

Windows along the box (the tool tip's travel x from the box's start, L the box length): the
steady window is 0.2 L .. 0.65 L (for the paper's 3 m: 0.6 .. 1.95 m, after the entry rise and
before the last metre's wall rise), the end window the last third."""
import math
import os
import re
import sys

import yaml

PAPER = {
    "sensor_mm": (441.4, 18.7, 40.7),  # forward, up, left: the sensor's end displacement (Fig. 10)
    "sensor_still_mm": 1000.0,        # the sensor does not move for the first 1000 mm of HP travel
    "bulk_density": 1402.0,           # kg/m^3, spheres of 2900 kg/m^3 (another model's: WORK_DIR/config/model.yaml)
    "hp_cone_area_m2": 3.33e-4,       # projected cross-section of the HP cone
    "hp_speed_mps": 0.5,              # the pass speed
    "gyro_range_dps": 125.0,          # the MARG sensor's gyroscope range (section 2.3)
}
TARGETS = {"hp_wall_s": 1800.0, "sweep_wall_s": 1800.0, "bed_build_s": 600.0, "bulk_density_rel": 0.05,
           "sensor_forward_rel": 0.30}


def load_run(path):
    with open(path) as f:
        doc = yaml.safe_load(f)
    cols = doc["pass"]["columns"]
    rows = doc["pass"]["rows"]
    data = {c: [r[k] for r in rows] for k, c in enumerate(cols)}
    return data, doc.get("metadata", {})


def cost(path):
    line = ""
    if os.path.exists(path):
        for l in open(path):
            if l.startswith("cost:"):
                line = l
    nums = lambda pat: float(re.search(pat, line).group(1)) if re.search(pat, line) else float("nan")
    return {"prepare_s": nums(r"ready in ([\d.]+) s"), "wall_s": nums(r"replay ([\d.]+) s wall"),
            "steps": nums(r"wall, (\d+) steps"), "rate": nums(r"steps, ([\d.e+]+) sphere-steps/s"),
            "active_rate": nums(r", ([\d.e+]+) active sphere-steps/s"), "active": nums(r"s, (\d+) of"),
            "spheres": nums(r"of (\d+) spheres")}


def mean(v):
    return sum(v) / len(v) if v else float("nan")


def window(x, y, lo, hi):
    return [b for a, b in zip(x, y) if lo <= a <= hi]


def verdict(ok):
    return "met" if ok else "MISSED"


FORCE = {"hp": "hp_cone_force_n", "sweep": "sweep_force_n"}


def passRecord(work, tool):
    """(path, columns from the box's start on, x in the box, metadata, (lo, hi, steady mean,
    last-third mean) of the tool's force) of WORK_DIR/TOOL.run.yaml, or of the rows up to a
    blow-up; None when the pass has not run."""
    path = os.path.join(work, tool + ".run.yaml")
    blown = os.path.join(work, tool + ".run.part.blowup.yaml")  # soilbin twin keeps the rows up to a blow-up
    if not os.path.exists(path) and os.path.exists(blown):
        path = blown
    if not os.path.exists(path):
        return None
    data, meta = load_run(path)
    start = meta.get("box_start_bin_x_m", 0.0)
    keep = [k for k, v in enumerate(data["x_m"]) if v - start >= 0]  # the record's rest row at bin x 0 lies before the box
    data = {c: [v[k] for k in keep] for c, v in data.items()}
    x = [v - start for v in data["x_m"]]
    length = max(x)
    lo, hi = 0.2 * length, 0.65 * length
    f = data[FORCE[tool]]
    return path, data, x, meta, (lo, hi, mean(window(x, f, lo, hi)), mean(window(x, f, length * 2 / 3, length)))


def sensorRotation(data, x):
    """The sensor's rotation rate between rows (the pass at 0.5 m/s) against the paper's gyro
    range (125 deg/s): a MARG sensor whose gyro saturates loses its orientation, and the
    fused trajectory with it."""
    q = list(zip(*(data[c] for c in ("sensor_qw", "sensor_qx", "sensor_qy", "sensor_qz"))))
    rates, total = [], 0.0
    for k in range(1, len(q)):
        dot = min(1.0, abs(sum(a * b for a, b in zip(q[k], q[k - 1]))))
        angle = 2.0 * math.acos(dot)
        total += angle
        dt = (x[k] - x[k - 1]) / PAPER["hp_speed_mps"]
        if dt > 1e-9:
            rates.append(math.degrees(angle / dt))
    rates.sort()
    over = sum(r > PAPER["gyro_range_dps"] for r in rates)
    p90 = rates[int(0.9 * (len(rates) - 1))] if rates else float("nan")
    return ("hp: sensor rotation", f"{math.degrees(total):.0f} deg in all; rate 90th percentile {p90:.0f} deg/s, "
            f"highest {max(rates, default=float('nan')):.0f} deg/s; {over} of {len(rates)} rows above "
            f"{PAPER['gyro_range_dps']:.0f} deg/s", f"the paper's gyro range: {PAPER['gyro_range_dps']:.0f} deg/s",
            "SATURATES" if over else "within range")


def fusedThroughTheChain(text):
    """The `soilbin fuse` lines of hp.fuse.txt: quality and the error against the run record."""
    quality = re.search(r"quality (\w+)", text)
    error = re.search(r"end error ([\d.]+) mm \(([\d.]+) % of path", text)
    notes = "; ".join(m.group(1) for m in re.finditer(r"note: ([^:\n]+)", text))
    ours = (f"quality {quality.group(1) if quality else '?'}; end error "
            f"{error.group(1) + ' mm (' + error.group(2) + ' % of path)' if error else '?'}" + (f"; {notes}" if notes else ""))
    good = bool(quality and quality.group(1) == "good" and error and float(error.group(2)) <= 3.0)
    return ("hp: sensor fused through the chain", ours, "quality good, end error <= 3 % of path (issue 12)", verdict(good))


def main():
    work, tools = sys.argv[1], sys.argv[2:] or ["hp", "sweep"]
    model_file = os.path.join(work, "config", "model.yaml")  # written by make_configs.py (absent: spheres_2900)
    if os.path.exists(model_file):
        with open(model_file) as f:
            PAPER["bulk_density"] = yaml.safe_load(f)["paper_bulk_density_kg_per_m3"]
    figs = os.path.join(work, "figures")
    os.makedirs(figs, exist_ok=True)
    rows = []
    plots = {}
    for tool in tools:
        record = passRecord(work, tool)
        if record is None:
            rows.append((tool, "not run", "", ""))
            continue
        path, data, x, meta, (lo, hi, steady, end) = record
        blew_up = "blow_up_time_s" in meta
        if blew_up:
            rows.append((f"{tool}: DEM blow-up", f"at t = {meta['blow_up_time_s']:.3f} s, cart x {data['x_m'][-1]:.3f} m: "
                         f"the rows below end there ({os.path.basename(path)}; the reason: {tool}.log)",
                         "the whole pass", "MISSED"))
        c = cost(os.path.join(work, tool + ".cost.txt"))
        start = meta.get("box_start_bin_x_m", 0.0)
        length = max(x)
        plots[tool] = (x, data[FORCE[tool]])
        rows.append((f"{tool}: bed", f"{meta.get('spheres', 0):.0f} spheres, bulk density "
                     f"{meta.get('bulk_density_kg_per_m3', 0):.0f} kg/m^3 (away from the walls "
                     f"{meta.get('core_bulk_density_kg_per_m3', 0):.0f})", f"{PAPER['bulk_density']:.0f} kg/m^3 (within 5 %)",
                     verdict(abs(meta.get("bulk_density_kg_per_m3", 0) / PAPER["bulk_density"] - 1) <= TARGETS["bulk_density_rel"])))
        cached = c["prepare_s"] < 5.0 or math.isnan(c["prepare_s"])  # (nan: no cost line after a blow-up)
        rows.append((f"{tool}: bed and tool ready", "not timed here (read from the cache, or the run blew up)" if cached else
                     f"{c['prepare_s']:.0f} s (deposition, trench and sensor, tool)",
                     f"<= {TARGETS['bed_build_s']:.0f} s per seed", "" if cached else verdict(c["prepare_s"] <= TARGETS["bed_build_s"])))
        wall_target = TARGETS[tool + "_wall_s"]
        if not blew_up:
            rows.append((f"{tool}: replay wall time", f"{c['wall_s']:.0f} s for {length:.2f} m of travel "
                         f"({c['steps']:.0f} steps, time step {meta.get('time_step_s', 0):.3g} s)",
                         f"<= {wall_target:.0f} s for 3 m",
                         verdict(c["wall_s"] * 3.0 / max(length, 1e-9) <= wall_target) +
                         f" (x{c['wall_s'] * 3.0 / max(length, 1e-9) / wall_target:.2f} of the target, scaled to 3 m)"))
            rows.append((f"{tool}: speed", f"{c['rate']:.3g} sphere-steps/s, {c['active_rate']:.3g} active; "
                         f"{c['active']:.0f} of {c['spheres']:.0f} spheres active on average", "", ""))
        if tool == "hp":
            area = PAPER["hp_cone_area_m2"]
            rows.append(("hp: CPR", f"steady {steady / area / 1e3:.0f} kPa (x {lo:.2f}-{hi:.2f} m), last third "
                         f"{end / area / 1e3:.0f} kPa ({(end / steady - 1) * 100:+.0f} %)",
                         "rise, fluctuation about a mean, wall rise in the last 1 m", ""))
            if "sensor_x_m" in data:
                sx, sy, sz = data["sensor_x_m"], data["sensor_y_m"], data["sensor_z_m"]
                d = ((sx[-1] - sx[0]) * 1e3, (sz[-1] - sz[0]) * 1e3, (sy[-1] - sy[0]) * 1e3)
                moved = next((xi for xi, a, b, cc in zip(x, sx, sy, sz)
                              if ((a - sx[0]) ** 2 + (b - sy[0]) ** 2 + (cc - sz[0]) ** 2) ** 0.5 > 0.005), None)
                rows.append(("hp: sensor at the blow-up" if blew_up else "hp: sensor end displacement",
                             f"{d[0]:.1f} ahead, {d[1]:.1f} up, {d[2]:.1f} left (mm)", "441.4 ahead, 18.7 up, 40.7 left",
                             ("MISSED (the pass did not end)" if blew_up else
                              verdict(abs(d[0] / PAPER["sensor_mm"][0] - 1) <= TARGETS["sensor_forward_rel"])) +
                             f" (forward {d[0] / PAPER['sensor_mm'][0] * 100:.0f} % of the paper's)"))
                sensor_box_x = sx[0] - start
                rows.append(("hp: sensor starts moving", "never" if moved is None else
                             f"at {moved * 1e3:.0f} mm of HP travel ({(sensor_box_x - moved) * 1e3:.0f} mm before the tip reaches it)",
                             "after 1000 mm of HP travel (sensor at 1500 mm)", ""))
                # the paper's sequence: carried forward and up with the pile, pushed to one side (at
                # 2000 mm of a 3000 mm pass, 500 mm past the sensor), left behind, falls into the furrow
                side = max(range(len(sy)), key=lambda k: abs(sy[k] - sy[0]))
                dx_end = sx[-1] - sx[0]
                left = next((k for k in range(len(sx)) if abs(sx[k] - sx[0] - dx_end) < 0.005), len(sx) - 1)
                peak_up = max(sz) - sz[0]
                rows.append(("hp: sensor sequence", f"highest {peak_up * 1e3:.1f} mm up; furthest aside "
                             f"{(sy[side] - sy[0]) * 1e3:.1f} mm with the tip {(x[side] - sensor_box_x) * 1e3:.0f} mm past "
                             f"it; left behind (within 5 mm of its end x) with the tip {(x[left] - sensor_box_x) * 1e3:.0f} mm past it, "
                             f"then {(sz[-1] - sz[left]) * 1e3:+.1f} mm in z",
                             "forward and up, aside with the tip ~500 mm past it, left behind, falls back", ""))
                plots["sensor"] = (sx, sy, sz, x)
                rows.append(sensorRotation(data, x))
                fused = os.path.join(work, "hp.fuse.txt")
                if os.path.exists(fused):
                    rows.append(fusedThroughTheChain(open(fused).read()))
        else:
            rows.append(("sweep: draught", f"steady {steady:.0f} N (x {lo:.2f}-{hi:.2f} m), last third {end:.0f} N "
                         f"({(end / steady - 1) * 100:+.0f} %)", "steady after the rise, then wall rise", ""))
    rows.append(("moving zone ahead of the HP at 2 m", "not measured (needs the particle velocities)",
                 "~300 mm at cone depth, > 500 mm at the surface", ""))
    w = [max(len(r[k]) for r in rows) for k in range(4)]
    print(f"{'':{w[0]}}  {'ours':{w[1]}}  {'paper / target':{w[2]}}  verdict")
    for r in rows:
        print(f"{r[0]:{w[0]}}  {r[1]:{w[1]}}  {r[2]:{w[2]}}  {r[3]}")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("figures: matplotlib missing (python3-matplotlib)")
        return
    if "hp" in plots:
        x, f = plots["hp"]
        plt.figure(figsize=(7, 3.5))
        plt.plot([v * 1e3 for v in x], [v / PAPER["hp_cone_area_m2"] / 1e3 for v in f], lw=0.8)
        plt.xlabel("HP displacement [mm]"); plt.ylabel("horizontal CPR [kPa]"); plt.title("HP CPR (cf. paper Fig. 14)")
        plt.tight_layout(); plt.savefig(os.path.join(figs, "fig14_hp_cpr.png"), dpi=120); plt.close()
    if "sweep" in plots:
        x, f = plots["sweep"]
        plt.figure(figsize=(7, 3.5))
        plt.plot([v * 1e3 for v in x], f, lw=0.8)
        plt.xlabel("tool displacement [mm]"); plt.ylabel("draught force [N]"); plt.title("sweep draught (cf. paper Fig. 16)")
        plt.tight_layout(); plt.savefig(os.path.join(figs, "fig16_sweep_draught.png"), dpi=120); plt.close()
    if "sensor" in plots:
        sx, sy, sz, _ = plots["sensor"]
        fig, ax = plt.subplots(1, 2, figsize=(9, 3.5))
        ax[0].plot([(v - sx[0]) * 1e3 for v in sx], [(v - sz[0]) * 1e3 for v in sz]); ax[0].set_xlabel("ahead [mm]")
        ax[0].set_ylabel("up [mm]"); ax[0].set_title("sensor, side view")
        ax[1].plot([(v - sx[0]) * 1e3 for v in sx], [(v - sy[0]) * 1e3 for v in sy]); ax[1].set_xlabel("ahead [mm]")
        ax[1].set_ylabel("left [mm]"); ax[1].set_title("sensor, top view")
        for a in ax:
            a.plot([PAPER["sensor_mm"][0]], [PAPER["sensor_mm"][1] if a is ax[0] else PAPER["sensor_mm"][2]], "r*",
                   label="paper's end position")
            a.legend(fontsize=7)
        fig.suptitle("displacement sensor (cf. paper Fig. 10)")
        fig.tight_layout(); fig.savefig(os.path.join(figs, "fig10_sensor.png"), dpi=120); plt.close(fig)
    print(f"figures: {figs}")


if __name__ == "__main__":
    main()
