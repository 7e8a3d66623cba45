#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""soilbin report: the comparison report of a diagnosis run directory (HTML + PNG).

Usage: soilbin_report.py <run_dir> [--out <dir>]      (default <run_dir>/report)

Reads <run_dir>/ledger.yaml (soilbin_model_ledger v1), signals/measured.yaml and
signals/<id>.yaml (soilbin_pass_signals v1), comparison/<id>.yaml (soilbin_comparison v1,
optional per version) and writes index.html with the figures of the paper (Figs 14-16, 19:
measurement vs every model version), the Table-4 analogue, residual maps, the effect ranking
of the baseline's diagnosis and the error history. Bad input exits 2 with a message naming
the file; the last line printed is the path of index.html.
"""
import argparse
import html
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import yaml  # noqa: E402

PAPER_ROWS = [  # (metric name, Table 4 row label)
    ("horizontal_cpr_rel_error", "horizontal CPR relative error [%]"),
    ("sweep_force_rel_error", "sweep tool draught force relative error [%]"),
    ("vertical_cpr_correlation_error", "vertical CPR correlation error 100(1 - r) [%]"),
    ("trajectory_mean_deviation", "displacement sensor trajectory mean deviation [%]"),
    ("max_deviation", "max deviation [%]"),
    ("average_deviation", "average deviation [%]"),
]
# Beside the paper's one-sided trajectory metric (simulated points to the measured path), which
# is blind to a simulated path much shorter than the measured one; not part of Table 4.
TRAJECTORY_ROWS = [
    ("trajectory_mean_deviation", "simulated to measured path (the paper's metric) [%]"),
    ("trajectory_reverse_deviation", "measured to simulated path [%]"),
    ("trajectory_end_error", "end-point displacement error [%]"),
]
MEASURED_COLOUR = "black"
VERSION_COLOURS = plt.get_cmap("tab10").colors
GROUPS = ["hp_cpr", "sweep", "vp_cpr", "trajectory"]
DPI = 110


class Loader(yaml.SafeLoader):
    """SafeLoader that also reads YAML 1.2 floats such as 1e-07 or 1e+06 (yaml-cpp writes them;
    PyYAML's YAML 1.1 rules would read them as strings)."""


Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9_]+)[eE][-+]?[0-9]+$"), list("-+0123456789."))


class ReportError(Exception):
    """Bad input: reported as 'soilbin_report: <file>: <what>' with exit code 2."""

    def __init__(self, path, what):
        super().__init__(f"{path}: {what}")


# ----------------------------------------------------------------------------- input
def load_yaml(path, fmt, role=""):
    """Load `path` (`role`: what it is, for the message) and check its format/version header."""
    if not os.path.isfile(path):
        raise ReportError(path, "file not found" + (f" ({role})" if role else ""))
    try:
        with open(path, encoding="utf-8") as f:
            doc = yaml.load(f, Loader=Loader)
    except (OSError, UnicodeDecodeError, yaml.YAMLError) as e:
        raise ReportError(path, f"cannot be read as YAML ({str(e).splitlines()[0]})")
    if not isinstance(doc, dict):
        raise ReportError(path, "is not a YAML mapping")
    if doc.get("format") != fmt:
        raise ReportError(path, f"format is {short(doc.get('format'))}, expected {fmt!r}")
    if doc.get("version") != 1 or isinstance(doc.get("version"), bool):
        raise ReportError(path, f"version is {short(doc.get('version'))}, expected 1 (format {fmt})")
    return doc


def short(value):
    r = repr(value)
    return r if len(r) <= 60 else r[:57] + "..."


def number(value, path, where):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ReportError(path, f"{where}: {short(value)} is not a number")
    return float(value)


def numbers(value, path, where):
    if value is None:
        return np.zeros(0)
    if not isinstance(value, list):
        raise ReportError(path, f"{where}: expected a list of numbers, got {short(value)}")
    return np.array([number(v, path, f"{where}[{i}]") for i, v in enumerate(value)], dtype=float)


def seq(value, path, where):
    """A list (absent: empty)."""
    if value is None:
        return []
    if not isinstance(value, list):
        raise ReportError(path, f"{where}: expected a list, got {short(value)}")
    return value


def mapping(doc, key, path):
    """The mapping under `key` (absent: empty)."""
    v = doc.get(key)
    if v is None:
        return {}
    if not isinstance(v, dict):
        raise ReportError(path, f"{key}: expected a mapping, got {short(v)}")
    return v


def text(doc, key, path, where=""):
    """The string under `key` (absent: ""); `where` locates `doc` in the file."""
    v = doc.get(key)
    if v is None:
        return ""
    if not isinstance(v, (str, int, float)) or isinstance(v, bool):
        raise ReportError(path, f"{where + '.' if where else ''}{key}: {short(v)} is not a string")
    return str(v)


def paired(doc, key, xs, ys, path):
    """Two equally long numeric lists of the mapping `key` (absent: empty)."""
    m = mapping(doc, key, path)
    x, y = numbers(m.get(xs), path, f"{key}.{xs}"), numbers(m.get(ys), path, f"{key}.{ys}")
    if len(x) != len(y):
        raise ReportError(path, f"{key}: {xs} has {len(x)} values but {ys} has {len(y)}")
    return x, y


def load_signals(path, role):
    doc = load_yaml(path, "soilbin_pass_signals", role)
    s = {"label": text(doc, "label", path), "description": text(doc, "description", path)}
    s["hp"] = paired(doc, "hp", "x_m", "cpr_pa", path)
    s["sweep"] = paired(doc, "sweep", "x_m", "force_n", path)
    s["vp"] = []
    for i, p in enumerate(seq(doc.get("vp"), path, "vp")):
        if not isinstance(p, dict):
            raise ReportError(path, f"vp[{i}]: expected a mapping")
        d = numbers(p.get("depth_m"), path, f"vp[{i}].depth_m")
        c = numbers(p.get("cpr_pa"), path, f"vp[{i}].cpr_pa")
        if len(d) != len(c):
            raise ReportError(path, f"vp[{i}]: depth_m has {len(d)} values but cpr_pa has {len(c)}")
        x = number(p.get("x_m", 0.0), path, f"vp[{i}].x_m")
        y = number(p.get("y_m", 0.0), path, f"vp[{i}].y_m")
        keep = np.isfinite(d) & np.isfinite(c)
        d, c = d[keep], c[keep]
        if len(d) >= 2:
            order = np.argsort(d)
            s["vp"].append({"x": x, "y": y, "depth": d[order], "cpr": c[order]})
    t = mapping(doc, "trajectory", path)
    cx = numbers(t.get("cart_x_m"), path, "trajectory.cart_x_m")
    rows = []
    for i, p in enumerate(seq(t.get("position_m"), path, "trajectory.position_m")):
        if not isinstance(p, list) or len(p) != 3:
            raise ReportError(path, f"trajectory.position_m[{i}]: expected [x, y, z], got {short(p)}")
        rows.append([number(v, path, f"trajectory.position_m[{i}][{k}]") for k, v in enumerate(p)])
    if len(cx) not in (0, len(rows)):
        raise ReportError(path, f"trajectory: cart_x_m has {len(cx)} values but position_m has {len(rows)}")
    s["trajectory"] = np.array(rows, dtype=float).reshape(-1, 3)
    left_out = t.get("left_out", [])
    if not isinstance(left_out, list) or not all(isinstance(r, str) for r in left_out):
        raise ReportError(path, f"trajectory.left_out: expected a list of reasons, got {short(left_out)}")
    s["trajectory_left_out"] = left_out
    return s


def load_metrics(items, path, where):
    if items is None:
        return {}
    if not isinstance(items, list):
        raise ReportError(path, f"{where}: expected a list of metrics")
    out = {}
    for i, m in enumerate(items):
        if not isinstance(m, dict) or "name" not in m:
            raise ReportError(path, f"{where}[{i}]: expected a metric mapping with a name")
        w = f"{where}[{i}] ({m['name']})"
        out.setdefault(str(m["name"]), {
            "measured": number(m.get("measured", 0.0), path, w + ".measured"),
            "simulated": number(m.get("simulated", 0.0), path, w + ".simulated"),
            "error": number(m.get("error"), path, w + ".error"),
            "unit": text(m, "unit", path, w), "window": text(m, "window", path, w)})
    return out


def load_ledger(path):
    doc = load_yaml(path, "soilbin_model_ledger", "the model ledger of the run")
    items = doc.get("versions")
    if not isinstance(items, list) or not items:
        raise ReportError(path, "versions: expected a non-empty list of model versions")
    versions, seen = [], set()
    for i, v in enumerate(items):
        if not isinstance(v, dict) or not v.get("id"):
            raise ReportError(path, f"versions[{i}]: expected a mapping with an id")
        vid = text(v, "id", path, f"versions[{i}]")
        if vid in seen:
            raise ReportError(path, f"versions[{i}]: duplicate version id {vid!r}")
        seen.add(vid)
        versions.append({"id": vid, "parent": text(v, "parent", path, f"versions[{i}]"),
                         "description": text(v, "description", path, f"versions[{i}]"),
                         "effects": seq(v.get("effects"), path, f"versions[{i}].effects"),
                         "metrics": load_metrics(v.get("metrics"), path, f"versions[{i}].metrics")})
    return versions


def load_attribution(a, path):
    if not isinstance(a, dict):
        raise ReportError(path, "attribution: expected a mapping")
    out = {"verdict": text(a, "verdict", path, "attribution"),
           "summary": text(a, "summary", path, "attribution")}
    for k in ("residual_chi2", "remainder_chi2", "dof"):
        out[k] = number(a.get(k, float("nan")), path, f"attribution.{k}")
    out["ranking"], out["unexplained"] = [], []
    for i, c in enumerate(seq(a.get("ranking"), path, "attribution.ranking")):
        w = f"attribution.ranking[{i}]"
        if not isinstance(c, dict) or "effect" not in c:
            raise ReportError(path, f"{w}: expected a mapping with an effect")
        e = {"effect": text(c, "effect", path, w), "parameter": text(c, "parameter", path, w)}
        for k in ("score", "confidence", "fraction_alone", "fraction_joint"):
            e[k] = number(c.get(k), path, f"{w}.{k}")
        for k in ("amplitude", "threshold", "detectable_amplitude"):
            e[k] = number(c[k], path, f"{w}.{k}") if k in c else None
        for k, default in (("significant", False), ("detectable", True)):
            if not isinstance(c.get(k, default), bool):
                raise ReportError(path, f"{w}.{k}: {short(c.get(k))} is not true/false")
            e[k] = c.get(k, default)
        e["ambiguous_with"] = [str(x) for x in seq(c.get("ambiguous_with"), path, f"{w}.ambiguous_with")]
        out["ranking"].append(e)
    for i, u in enumerate(seq(a.get("unexplained"), path, "attribution.unexplained")):
        w = f"attribution.unexplained[{i}]"
        if not isinstance(u, dict):
            raise ReportError(path, f"{w}: expected a mapping")
        out["unexplained"].append({
            "group": text(u, "group", path, w), "chi2": number(u.get("chi2"), path, w + ".chi2"),
            "share": number(u.get("share"), path, w + ".share"),
            "worst_component": text(u, "worst_component", path, w),
            "worst_sigma": number(u.get("worst_sigma", float("nan")), path, w + ".worst_sigma")})
    return out


def load_comparison(path):
    doc = load_yaml(path, "soilbin_comparison")
    c = {"metrics": load_metrics(doc.get("metrics"), path, "metrics"), "residual": None,
         "attribution": None}
    r = doc.get("residual")
    if r is not None:
        r = mapping(doc, "residual", path)
        names, groups, valid = (seq(r.get(k), path, f"residual.{k}") for k in ("names", "groups", "valid"))
        value = numbers(r.get("value"), path, "residual.value")
        if not (len(names) == len(groups) == len(value) == len(valid)):
            raise ReportError(path, f"residual: names/groups/value/valid have {len(names)}/{len(groups)}/"
                                    f"{len(value)}/{len(valid)} entries, expected equal lengths")
        for i, b in enumerate(valid):
            if not isinstance(b, bool):
                raise ReportError(path, f"residual.valid[{i}]: {short(b)} is not true/false")
        c["residual"] = {"names": [str(n) for n in names], "groups": [str(g) for g in groups],
                         "value": value, "valid": np.array(valid, dtype=bool)}
    if doc.get("attribution") is not None:
        c["attribution"] = load_attribution(doc["attribution"], path)
    return c


def load_run(run_dir):
    if not os.path.isdir(run_dir):
        raise ReportError(run_dir, "run directory not found")
    versions = load_ledger(os.path.join(run_dir, "ledger.yaml"))
    if not os.path.isdir(os.path.join(run_dir, "signals")):
        raise ReportError(os.path.join(run_dir, "signals"), "directory not found (the pass signals)")
    run = {"versions": versions, "notes": [],
           "measured": load_signals(os.path.join(run_dir, "signals", "measured.yaml"),
                                     "the measured pass set"),
           "selection": load_selection(os.path.join(run_dir, "selection.yaml"))}
    for i, v in enumerate(versions):
        v["colour"] = VERSION_COLOURS[i % len(VERSION_COLOURS)]
        v["signals"] = load_signals(os.path.join(run_dir, "signals", f"{v['id']}.yaml"),
                                    f"the signals of model version {v['id']} in ledger.yaml")
        cpath = os.path.join(run_dir, "comparison", f"{v['id']}.yaml")
        v["comparison"] = load_comparison(cpath) if os.path.isfile(cpath) else None
        if v["comparison"] is None:
            run["notes"].append(f"{v['id']}: no comparison/{v['id']}.yaml (metrics from the ledger only)")
        for name, m in (v["comparison"] or {}).get("metrics", {}).items():
            v["metrics"].setdefault(name, m)  # the ledger first, the comparison fills gaps
    return run


# ----------------------------------------------------------------------------- helpers
def legend_label(v):
    return f"{v['id']} — {v['description']}" if v["description"] else v["id"]


def measured_label(run):
    d = run["measured"]["description"]
    return f"measured — {d}" if d else "measured"


def pa_scale(values):
    peak = max((float(np.nanmax(np.abs(a))) for a in values if len(a)), default=0.0)
    return (1e-6, "MPa") if peak >= 1e6 else (1e-3, "kPa")


def save(fig, out_dir, name, written):
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, name), dpi=DPI)
    plt.close(fig)
    written.append(name)
    return name


def fmt_value(v):
    if not math.isfinite(v):
        return "n/a"
    return f"{v:,.0f}" if abs(v) >= 1000 else f"{v:.4g}"


def series_plot(run, key, ylabel, title, out_dir, name, written, pa=False):
    """Figs 14 and 16: a signal along the bin, measured vs every version."""
    curves = [(measured_label(run), MEASURED_COLOUR, run["measured"][key], 2.2)]
    curves += [(legend_label(v), v["colour"], v["signals"][key], 1.3) for v in run["versions"]]
    present = [c for c in curves if len(c[2][0]) >= 2]
    missing = [c[0].split(" — ")[0] for c in curves if len(c[2][0]) < 2]
    if not present:
        return None, f"No {title} signal in the pass set: section skipped."
    f, unit = pa_scale([c[2][1] for c in present]) if pa else (1.0, "N")
    fig, ax = plt.subplots(figsize=(9, 4.8))
    for label, colour, (x, y), lw in present:
        ax.plot(x, y * f, color=colour, lw=lw, label=label)
    ax.set_xlabel("tool displacement x [m]")
    ax.set_ylabel(f"{ylabel} [{unit}]")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    note = f"No {title} signal for: {', '.join(missing)}." if missing else None
    return save(fig, out_dir, name, written), note


def fig_hp(run, out_dir, written):
    return series_plot(run, "hp", "horizontal CPR", "horizontal CPR vs HP displacement (Fig. 14)",
                       out_dir, "hp_cpr.png", written, pa=True)


def fig_sweep(run, out_dir, written):
    return series_plot(run, "sweep", "draught force", "sweep draught force vs displacement (Fig. 16)",
                       out_dir, "sweep_force.png", written)


def vp_mean(pushes, grid):
    """Mean (and standard deviation) of the pushes covering each grid depth (NaN: none)."""
    stack = np.full((len(pushes), len(grid)), np.nan)
    for i, p in enumerate(pushes):
        inside = (grid >= p["depth"][0]) & (grid <= p["depth"][-1])
        stack[i, inside] = np.interp(grid[inside], p["depth"], p["cpr"])
    with np.errstate(all="ignore"):
        count = np.sum(np.isfinite(stack), axis=0)
        mean = np.where(count > 0, np.nansum(stack, axis=0) / np.maximum(count, 1), np.nan)
        sq = np.nansum((stack - mean) ** 2, axis=0)
        std = np.where(count > 1, np.sqrt(sq / np.maximum(count - 1, 1)), np.nan)
    return mean, std


def fig_vp(run, out_dir, written):
    sets = [(measured_label(run), MEASURED_COLOUR, run["measured"]["vp"])]
    sets += [(legend_label(v), v["colour"], v["signals"]["vp"]) for v in run["versions"]]
    present = [s for s in sets if s[2]]
    if not present:
        return None, "No vertical penetrometer pushes in the pass set: section skipped."
    lo = min(p["depth"][0] for s in present for p in s[2])
    hi = max(p["depth"][-1] for s in present for p in s[2])
    grid = np.linspace(lo, hi, 200)
    f, unit = pa_scale([p["cpr"] for s in present for p in s[2]])
    fig, (ax_m, ax_p) = plt.subplots(1, 2, figsize=(11, 5.5), sharey=True)
    for i, (label, colour, pushes) in enumerate(present):
        mean, std = vp_mean(pushes, grid)
        ax_m.plot(mean * f, grid * 100, color=colour, lw=2.2 if i == 0 else 1.5,
                  label=f"{label} (mean of {len(pushes)})")
        if i == 0 and len(pushes) > 1:
            ax_m.fill_betweenx(grid * 100, (mean - std) * f, (mean + std) * f, color=colour,
                               alpha=0.12, label="measured ± 1 s.d.")
        for k, p in enumerate(pushes):
            ax_p.plot(p["cpr"] * f, p["depth"] * 100, color=colour, lw=0.9, alpha=0.7,
                      label=label if k == 0 else None)
    for ax, title in ((ax_m, "mean of the pushes (Fig. 19)"), (ax_p, "each push")):
        ax.set_xlabel(f"vertical CPR [{unit}]")
        ax.set_title(title)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    ax_m.set_ylabel("depth below the surface [cm]")
    ax_m.invert_yaxis()
    missing = [s[0].split(" — ")[0] for s in sets if not s[2]]
    note = f"No vertical pushes for: {', '.join(missing)}." if missing else None
    return save(fig, out_dir, "vp_cpr.png", written), note


def trajectory_left_out_note(run):
    """Why the measured trajectory is not in the comparison, or None."""
    reasons = run["measured"].get("trajectory_left_out", [])
    if not reasons:
        return None
    return ("The measured sensor trajectory is left out of the comparison (residual, attribution and "
            "metrics): " + "; ".join(reasons) + ".")


def fig_trajectory(run, out_dir, written):
    png, note = fig_trajectory_plot(run, out_dir, written)
    left_out = trajectory_left_out_note(run)
    return png, " ".join(n for n in (left_out, note) if n) or None


def fig_trajectory_plot(run, out_dir, written):
    sets = [(measured_label(run), MEASURED_COLOUR, run["measured"]["trajectory"], 2.2)]
    sets += [(legend_label(v), v["colour"], v["signals"]["trajectory"], 1.3) for v in run["versions"]]
    present = [s for s in sets if len(s[2]) >= 2]
    if not present:
        return None, "No displacement-sensor trajectory in the pass set: section skipped."
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.8))
    planes = [(0, 2, "x-z plane"), (1, 2, "y-z plane"), (0, 1, "x-y plane")]
    for ax, (a, b, title) in zip(axes, planes):
        for label, colour, p, lw in present:
            ax.plot(p[:, a] * 1000, p[:, b] * 1000, color=colour, lw=lw, label=label)
            ax.plot(p[0, a] * 1000, p[0, b] * 1000, "o", color=colour, ms=4)
        ax.set_xlabel(f"{'xyz'[a]} [mm]")
        ax.set_ylabel(f"{'xyz'[b]} [mm]")
        ax.set_title(f"sensor trajectory, {title} (Fig. 15)")
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    missing = [s[0].split(" — ")[0] for s in sets if len(s[2]) < 2]
    note = f"No trajectory for: {', '.join(missing)} (dot: first sample)." if missing else None
    return save(fig, out_dir, "trajectory.png", written), note


# ----------------------------------------------------------------------------- Table 4
def table4_detail(name, m):
    """Measured/simulated values shown under the error, where they mean something."""
    if name in ("horizontal_cpr_rel_error", "sweep_force_rel_error"):
        return f"steady mean {fmt_value(m['measured'])} / {fmt_value(m['simulated'])} {m['unit']}"
    if name == "vertical_cpr_correlation_error":
        return f"r = {m['simulated']:.4f}"
    if name in ("trajectory_mean_deviation", "trajectory_reverse_deviation"):
        return f"path {fmt_value(m['measured'])} / {fmt_value(m['simulated'])} {m['unit']}"
    if name == "trajectory_end_error":
        return f"end displacement {fmt_value(m['measured'])} / {fmt_value(m['simulated'])} {m['unit']}"
    return ""


def table4(run, rows_spec=PAPER_ROWS, note=None):
    """(HTML table, text table) of the paper's Table 4 (or of `rows_spec`) per version."""
    vs = run["versions"]
    head = "".join(f"<th>{html.escape(v['id'])}<br><small>{html.escape(v['description'])}</small></th>"
                   for v in vs)
    rows, text_rows = [], []
    for name, label in rows_spec:
        cells, trow = [], [label]
        for v in vs:
            m = v["metrics"].get(name)
            if m is None:
                cells.append(f'<td class="na" data-metric="{name}" data-version="{html.escape(v["id"])}">—</td>')
                trow.append("-")
                continue
            detail = table4_detail(name, m)
            cells.append(f'<td data-metric="{name}" data-version="{html.escape(v["id"])}" '
                         f'data-error="{m["error"]!r}" data-measured="{m["measured"]!r}" '
                         f'data-simulated="{m["simulated"]!r}"><b>{m["error"]:.2f}</b>'
                         + (f"<br><small>{html.escape(detail)}</small>" if detail else "") + "</td>")
            trow.append(f"{m['error']:.2f}")
        rows.append(f"<tr><th class='row'>{html.escape(label)}</th>{''.join(cells)}</tr>")
        text_rows.append(trow)
    note = note or ("Error in %; under it measured / simulated (the steady-window means, the "
                    "correlation coefficient r of the mean CPR-depth curves, the path lengths).")
    table = (f"<table class='t4'><tr><th>metric</th>{head}</tr>{''.join(rows)}</table>"
             f"<p class='note'>{html.escape(note)}</p>")
    header = ["metric [%]"] + [v["id"] for v in vs]
    widths = [max(len(r[i]) for r in text_rows + [header]) for i in range(len(header))]
    line = lambda r: "  ".join(c.ljust(w) if i == 0 else c.rjust(w)  # noqa: E731
                               for i, (c, w) in enumerate(zip(r, widths)))
    txt = "\n".join([line(header), "  ".join("-" * w for w in widths)] + [line(r) for r in text_rows])
    return table, txt


# ----------------------------------------------------------------------------- residuals
def residual_layout(run):
    """The versions with a residual block and the common component list (first one's)."""
    with_r = [v for v in run["versions"] if v["comparison"] and v["comparison"]["residual"]]
    if not with_r:
        return [], []
    ref = with_r[0]["comparison"]["residual"]
    same = [v for v in with_r if v["comparison"]["residual"]["names"] == ref["names"]]
    return same, list(zip(ref["names"], ref["groups"]))


def residual_note(run, vs):
    """Which versions the residual figures leave out, and why."""
    out = [v["id"] for v in run["versions"] if v not in vs]
    if not out:
        return None
    return (f"Not drawn: {', '.join(out)} (no residual block, or a residual layout other than "
            f"{vs[0]['id']}'s).")


def group_spans(comps):
    spans, start = [], 0
    for i in range(1, len(comps) + 1):
        if i == len(comps) or comps[i][1] != comps[start][1]:
            spans.append((comps[start][1], start, i))
            start = i
    return spans


def fig_residual_map(run, out_dir, written):
    vs, comps = residual_layout(run)
    if not vs or not comps:
        return None, "No resolved residuals (comparison/<id>.yaml residual:) in the run: section skipped."
    note = residual_note(run, vs)
    vals = np.array([v["comparison"]["residual"]["value"] for v in vs]) * 100.0
    valid = np.array([v["comparison"]["residual"]["valid"] for v in vs])
    lim = max(1.0, float(np.nanmax(np.abs(np.where(valid, vals, 0.0)))))
    cmap = plt.get_cmap("RdBu_r").copy()
    cmap.set_bad("lightgrey")
    fig, ax = plt.subplots(figsize=(max(8.0, 0.24 * len(comps) + 2.5), 1.6 + 0.55 * len(vs)))
    im = ax.imshow(np.ma.masked_where(~valid, vals), cmap=cmap, vmin=-lim, vmax=lim, aspect="auto")
    for r, c in zip(*np.nonzero(~valid)):
        ax.text(c, r, "×", ha="center", va="center", fontsize=8, color="dimgrey")
    ax.set_yticks(range(len(vs)), [v["id"] for v in vs])
    ax.set_xticks(range(len(comps)), [n.split("/", 1)[-1] for n, _ in comps], rotation=90, fontsize=7)
    for g, a, b in group_spans(comps):
        if a > 0:
            ax.axvline(a - 0.5, color="black", lw=1.2)
        ax.text((a + b - 1) / 2, -0.7, g, ha="center", va="bottom", fontsize=9, weight="bold")
    ax.set_xlabel("resolved residual component (× = invalid)")
    ax.set_ylabel("model version")
    ax.set_title("resolved residuals (simulated − measured)/scale per version", fontsize=10, pad=22)
    fig.colorbar(im, ax=ax, label="residual [%]", pad=0.01)
    return save(fig, out_dir, "residual_map.png", written), note


def fig_residual_bars(run, out_dir, written):
    vs, comps = residual_layout(run)
    if not vs or not comps:
        return None, None
    spans = group_spans(comps)
    fig, axes = plt.subplots(len(spans), 1, figsize=(max(8.0, 0.3 * max(b - a for _, a, b in spans) * len(vs)
                                                          + 3), 2.6 * len(spans)), squeeze=False)
    width = 0.8 / len(vs)
    for ax, (g, a, b) in zip(axes[:, 0], spans):
        idx = np.arange(b - a)
        for k, v in enumerate(vs):
            r = v["comparison"]["residual"]
            val, ok = r["value"][a:b] * 100.0, r["valid"][a:b]
            off = idx + (k - (len(vs) - 1) / 2) * width
            ax.bar(off[ok], val[ok], width, color=v["colour"], label=v["id"])
            ax.plot(off[~ok], np.zeros((~ok).sum()), "x", color=v["colour"], ms=6)
        ax.axhline(0, color="black", lw=0.8)
        ax.set_xticks(idx, [n.split("/", 1)[-1] for n, _ in comps[a:b]], rotation=90, fontsize=7)
        ax.set_ylabel("residual [%]")
        ax.set_title(f"{g} (x = invalid component)", fontsize=9)
        ax.grid(axis="y", alpha=0.3)
    axes[0, 0].legend(fontsize=7, ncol=len(vs))
    return save(fig, out_dir, "residual_bars.png", written), None


# ----------------------------------------------------------------------------- ranking
def attribution_source(run):
    for v in run["versions"]:
        if v["comparison"] and v["comparison"]["attribution"]:
            return v
    return None


def fig_ranking(run, out_dir, written):
    v = attribution_source(run)
    if v is None:
        return None, "No attribution block in any comparison file (no diagnosis run): section skipped."
    rank = v["comparison"]["attribution"]["ranking"]
    if not rank:
        return None, f"The attribution of {v['id']} ranks no candidate effect."
    labels = [f"{c['effect']}\n({c['parameter']})" for c in rank]
    y = np.arange(len(rank))[::-1]
    fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(14, 1.4 + 0.8 * len(rank)), sharey=True)
    a1.barh(y + 0.2, [100 * c["fraction_alone"] for c in rank], 0.4, color="tab:blue", label="alone")
    a1.barh(y - 0.2, [100 * c["fraction_joint"] for c in rank], 0.4, color="tab:orange", label="joint (NNLS)")
    a1.set_xlabel("fraction of the residual explained [%]")
    a1.legend(fontsize=8)
    colours = ["tab:green" if c["significant"] else "tab:grey" for c in rank]
    hatches = ["//" if c["ambiguous_with"] else "" for c in rank]
    for yy, c, col, h in zip(y, rank, colours, hatches):
        a2.barh(yy, c["score"], 0.6, color=col, hatch=h, edgecolor="black")
        if c["threshold"] is not None:
            a2.plot([c["threshold"]] * 2, [yy - 0.4, yy + 0.4], color="red", lw=2)
    scores = [c["score"] for c in rank if c["score"] > 0]
    if scores and max(scores) / min(scores) > 100:
        a2.set_xscale("log")
    has_thr = any(c["threshold"] is not None for c in rank)
    a2.set_xlabel("score test S (green: significant, // ambiguous" + (", red: threshold)" if has_thr else ")"))
    a3.barh(y, [c["confidence"] for c in rank], 0.6, color=colours, edgecolor="black")
    a3.set_xlim(0, 1)
    a3.set_xlabel("confidence erf(√(S/2)) [1]")
    a1.set_yticks(y, labels, fontsize=8)
    for ax in (a1, a2, a3):
        ax.grid(axis="x", alpha=0.3)
    fig.suptitle(f"effect ranking from the diagnosis of {v['id']}", fontsize=10)
    note = None if has_thr else "The ranking carries no score threshold (not in the comparison record)."
    return save(fig, out_dir, "effect_ranking.png", written), note


def load_selection(path):
    """selection.yaml of the run directory (soilbin_selection v1), or None when absent."""
    if not os.path.isfile(path):
        return None
    doc = load_yaml(path, "soilbin_selection")
    out = {"verdict": text(doc, "verdict", path, ""), "chosen": str(doc.get("chosen") or ""),
           "ambiguous": bool(doc.get("ambiguous", False)),
           "components": number(doc.get("components", float("nan")), path, "components"),
           "penalty": number(doc.get("penalty_per_parameter", float("nan")), path, "penalty_per_parameter"),
           "models": [], "differences": []}
    for i, m in enumerate(seq(doc.get("models"), path, "models")):
        w = f"models[{i}]"
        if not isinstance(m, dict):
            raise ReportError(path, f"{w}: expected a mapping")
        out["models"].append({"model": text(m, "model", path, w), "parameter": str(m.get("parameter") or ""),
                              **{k: number(m.get(k), path, f"{w}.{k}") for k in ("value", "chi2", "ic", "probability")},
                              "failed": str(m.get("failed") or "")})
    for i, d in enumerate(seq(doc.get("differences"), path, "differences")):
        out["differences"].append({"component": text(d, "component", path, f"differences[{i}]"),
                                   "sigma": number(d.get("sigma"), path, f"differences[{i}].sigma")})
    return out


def selection_html(run):
    s = run.get("selection")
    if s is None:
        return "<p class='note'>No selection.yaml in the run directory (a run before the calibrated-fit selection).</p>"
    rows = "".join(
        f"<tr><td>{html.escape(m['model'])}</td><td>{html.escape(m['parameter']) or '—'}</td>"
        f"<td>{'—' if m['model'] == 'baseline' else format(m['value'], '.4g')}</td>"
        f"<td>{m['chi2']:.2f}</td><td>{m['ic']:.2f}</td><td>{100 * m['probability']:.1f}</td>"
        f"<td>{html.escape(m['failed']) or '—'}</td></tr>" for m in s["models"])
    diffs = ", ".join(f"{html.escape(d['component'])} ({d['sigma']:+.1f} σ)" for d in s["differences"][:3])
    return (f"<p><b>{html.escape(s['verdict'])}</b></p>"
            "<table><tr><th>model</th><th>parameter</th><th>calibrated value</th><th>χ²</th><th>IC</th>"
            f"<th>probability [%]</th><th>failure</th></tr>{rows}</table>"
            f"<p class='note'>{s['components']:.0f} residual components; IC = χ² + {s['penalty']:.2f} per "
            "parameter; probability ∝ exp(−IC/2) over the models compared"
            + (f"; the best two differ most in {diffs}" if diffs else "") + ".</p>")


def ranking_html(run):
    v = attribution_source(run)
    if v is None:
        return ""
    a = v["comparison"]["attribution"]
    fmt = lambda x: "—" if x is None else f"{x:.4g}"  # noqa: E731
    rows = "".join(
        f"<tr><td>{i + 1}</td><td>{html.escape(c['effect'])}</td><td>{html.escape(c['parameter'])}</td>"
        f"<td>{fmt(c['score'])}</td><td>{fmt(c['threshold'])}</td><td>{c['confidence']:.3f}</td>"
        f"<td>{100 * c['fraction_alone']:.1f}</td><td>{100 * c['fraction_joint']:.1f}</td>"
        f"<td>{fmt(c['amplitude'])}</td><td>{'yes' if c['significant'] else 'no'}</td>"
        f"<td>{'yes' if c['detectable'] else 'no'}</td><td>{fmt(c['detectable_amplitude'])}</td>"
        f"<td>{html.escape(', '.join(c['ambiguous_with'])) or '—'}</td></tr>" for i, c in enumerate(a["ranking"]))
    unexp = "".join(
        f"<tr><td>{html.escape(u['group'])}</td><td>{u['chi2']:.4g}</td><td>{100 * u['share']:.1f}</td>"
        f"<td>{html.escape(u['worst_component'])}</td><td>{u['worst_sigma']:.3g}</td></tr>"
        for u in a["unexplained"])
    out = (f"<p><b>Verdict ({html.escape(v['id'])}): {html.escape(a['verdict'])}</b></p>"
           f"<p>{html.escape(a['summary'])}</p>"
           f"<p>residual χ² = {a['residual_chi2']:.4g}, remainder χ² = {a['remainder_chi2']:.4g}, "
           f"dof = {a['dof']:.0f}</p>"
           "<table><tr><th>rank</th><th>effect</th><th>parameter</th><th>score S</th><th>threshold</th>"
           "<th>confidence</th><th>alone [%]</th><th>joint [%]</th><th>amplitude</th><th>significant</th>"
           f"<th>detectable</th><th>detectable from</th><th>fingerprints alike</th></tr>{rows}</table>"
           "<p class='note'>Screening: the score test of one linearised step per effect; "
           "'detectable from' is the smallest parameter value this noise floor lets it find. The "
           "choice is made by calibrated fit (below).</p>")
    out += "<h3>Unexplained</h3>"
    if unexp:
        out += ("<table><tr><th>group</th><th>χ²</th><th>share [%]</th><th>worst component</th>"
                f"<th>worst [σ]</th></tr>{unexp}</table>")
    else:
        out += "<p class='note'>Nothing left unexplained above the noise floor.</p>"
    return out


# ----------------------------------------------------------------------------- history
def fig_history(run, out_dir, written):
    vs = run["versions"]
    series = [(label, [v["metrics"].get(name, {}).get("error", np.nan) for v in vs], name)
              for name, label in PAPER_ROWS]
    series = [s for s in series if np.any(np.isfinite(s[1]))]
    if not series:
        return None, "No paper metric in the ledger or the comparison files: section skipped."
    x = np.arange(len(vs))
    fig, ax = plt.subplots(figsize=(max(7.0, 1.2 * len(vs) + 4), 4.8))
    for label, ys, name in series:
        bold = name in ("max_deviation", "average_deviation")
        ax.plot(x, ys, marker="o", lw=2.8 if bold else 1.4, ls="-" if bold else "--", alpha=0.6 if bold else 1,
                zorder=2 if bold else 3, label=label.replace(" [%]", ""))
        if name == "average_deviation":
            for xi, yi in zip(x, ys):
                if math.isfinite(yi):
                    ax.annotate(f"{yi:.1f}", (xi, yi), textcoords="offset points", xytext=(4, 6), fontsize=8)
    ax.set_xticks(x, [v["id"] for v in vs])
    ax.set_xlabel("model version (ledger order)")
    ax.set_ylabel("error [%]")
    ax.set_ylim(bottom=0)
    ax.set_title("error history")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return save(fig, out_dir, "error_history.png", written), None


# ----------------------------------------------------------------------------- HTML
CSS = ("body{font-family:sans-serif;max-width:1400px;margin:2em auto;color:#222}"
       "table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid #bbb;padding:4px 8px;"
       "text-align:right}th.row,td:first-child{text-align:left}.note{color:#855;font-style:italic}"
       "img{max-width:100%;border:1px solid #ddd}")


def section(title, body_parts):
    return f"<h2>{html.escape(title)}</h2>\n" + "\n".join(body_parts)


def figure_parts(result):
    png, note = result
    parts = [f'<p><img src="{png}" alt="{png}"></p>'] if png else []
    if note:
        parts.append(f"<p class='note'>{html.escape(note)}</p>")
    return parts


def write_report(run, run_dir, out_dir):
    written = []
    t4_html, t4_text = table4(run)
    legend = "".join(f"<li><span style='color:{matplotlib.colors.to_hex(v['colour'])}'>■</span> "
                     f"<b>{html.escape(v['id'])}</b> {html.escape(v['description'])}"
                     f"{' (parent ' + html.escape(v['parent']) + ')' if v['parent'] else ''}</li>"
                     for v in run["versions"])
    body = [f"<h1>soilbin_twin comparison report</h1><p>Run directory: <code>{html.escape(run_dir)}"
            f"</code></p><ul><li>■ <b>measured</b> {html.escape(run['measured']['description'])}</li>"
            f"{legend}</ul>"]
    body += [f"<p class='note'>{html.escape(n)}</p>" for n in run["notes"]]
    body.append(section("Horizontal CPR vs displacement", figure_parts(fig_hp(run, out_dir, written))))
    body.append(section("Sweep draught force vs displacement", figure_parts(fig_sweep(run, out_dir, written))))
    body.append(section("Vertical CPR vs depth", figure_parts(fig_vp(run, out_dir, written))))
    body.append(section("Displacement-sensor trajectory", figure_parts(fig_trajectory(run, out_dir, written))))
    body.append(section("Deviations (Table 4 analogue)", [t4_html]))
    traj_html, _ = table4(run, TRAJECTORY_ROWS,
                          "Error in % of the measured path length; under it measured / simulated. The paper's "
                          "metric is one-sided: a simulated path much shorter than the measured one reads near 0 "
                          "there, the other two rows see it.")
    left_out = trajectory_left_out_note(run)
    body.append(section("Trajectory error, both ways",
                        [traj_html] + ([f"<p class='note'>{html.escape(left_out)}</p>"] if left_out else [])))
    body.append(section("Where it fails: resolved residuals",
                        figure_parts(fig_residual_map(run, out_dir, written))
                        + figure_parts(fig_residual_bars(run, out_dir, written))))
    body.append(section("Which effect is missing: calibrated fit", [selection_html(run)]))
    body.append(section("Screening: ranking of the fingerprints",
                        figure_parts(fig_ranking(run, out_dir, written)) + [ranking_html(run)]))
    body.append(section("Error history", figure_parts(fig_history(run, out_dir, written))))
    index = os.path.join(out_dir, "index.html")
    with open(index, "w", encoding="utf-8") as f:
        f.write(f"<!DOCTYPE html>\n<html><head><meta charset='utf-8'><title>soilbin report</title>"
                f"<style>{CSS}</style></head><body>\n" + "\n".join(body) + "\n</body></html>\n")
    return index, t4_text, written


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("run_dir", help="run directory written by soilbin diagnose")
    p.add_argument("--out", help="output directory (default <run_dir>/report)")
    args = p.parse_args(argv)
    out_dir = args.out or os.path.join(args.run_dir, "report")
    try:
        run = load_run(args.run_dir)
        try:
            os.makedirs(out_dir, exist_ok=True)
        except OSError as e:
            raise ReportError(out_dir, f"cannot create the output directory ({e.strerror})")
        try:
            index, t4_text, written = write_report(run, os.path.abspath(args.run_dir), out_dir)
        except OSError as e:
            raise ReportError(e.filename or out_dir, f"cannot write the report ({e.strerror or e})")
    except ReportError as e:
        print(f"soilbin_report: error: {e}", file=sys.stderr)
        return 2
    for n in run["notes"]:
        print(f"note: {n}", file=sys.stderr)
    if trajectory_left_out_note(run):
        print(f"note: {trajectory_left_out_note(run)}", file=sys.stderr)
    print("Deviations of the model versions from the measurement (Table 4 analogue):")
    print(t4_text)
    print(f"{len(written)} figures: {', '.join(written)}")
    print(os.path.abspath(index))
    return 0


if __name__ == "__main__":
    sys.exit(main())
