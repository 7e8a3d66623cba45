#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Tests of scripts/report/soilbin_report.py on a small synthetic run directory.

Run: /usr/bin/python3 test/report/test_soilbin_report.py  (CTest: report.soilbin_report).
The run directory is written by hand here: 2 model versions, HP, sweep, 5 VP pushes, a
sensor trajectory, and an attribution block with 2 ranked effects and one unexplained group.
"""
import math
import os
import re
import shutil
import subprocess
import tempfile
import unittest

SCRIPT = os.environ.get("SOILBIN_REPORT") or os.path.join(
    os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts", "report", "soilbin_report.py")
PYTHON = "/usr/bin/python3"

# Table 4 per version: name -> (measured, simulated, error [%], unit).
TABLE4 = {
    "v0": {"horizontal_cpr_rel_error": (1.0e6, 8.1e5, 19.0, "Pa"),
           "sweep_force_rel_error": (420.0, 819.3, 95.07, "N"),
           "vertical_cpr_correlation_error": (1.0, 0.874, 12.6, "1"),
           "trajectory_mean_deviation": (0.1523, 0.1311, 8.45, "m"),
           "max_deviation": (0.0, 95.07, 95.07, "%"),
           "average_deviation": (0.0, 33.78, 33.78, "%")},
    "v1": {"horizontal_cpr_rel_error": (1.0e6, 9.72e5, 2.8, "Pa"),
           "sweep_force_rel_error": (420.0, 447.3, 6.5, "N"),
           "vertical_cpr_correlation_error": (1.0, 0.981, 1.9, "1"),
           "trajectory_mean_deviation": (0.1523, 0.1488, 3.1, "m"),
           "max_deviation": (0.0, 6.5, 6.5, "%"),
           "average_deviation": (0.0, 3.575, 3.575, "%")},
}
DESCRIPTIONS = {"v0": "baseline", "v1": "+depth_compaction calibrated"}


def flow(values):
    return "[" + ", ".join(f"{v:.6g}" for v in values) + "]"


def signals_yaml(label, gain, depth_gain, traj_gain, sweep=True):
    """A plausible pass set; `gain` scales the forces, depth_gain tilts the VP curves."""
    xs = [0.05 * i for i in range(61)]                      # 0 .. 3 m
    hp = [gain * 1.0e6 * (1 - math.exp(-x / 0.3)) * (1 + 0.3 * max(0.0, x - 2.5)) for x in xs]
    sw = [gain * 420.0 * (1 - math.exp(-x / 0.2)) + 15 * math.sin(7 * x) for x in xs]
    vp = []
    for k in range(5):
        depth = [0.01 * i for i in range(1, 46)]           # 1 .. 45 cm
        cpr = [(0.4e6 + 2.2e6 * d * (1 + depth_gain * (d - 0.25))) * (1 + 0.04 * (k - 2)) for d in depth]
        vp.append(f"  - {{x_m: {0.5 + 0.5 * k:.2f}, y_m: 0.0, depth_m: {flow(depth)}, cpr_pa: {flow(cpr)}}}")
    cart = [1.0 + 0.02 * i for i in range(51)]
    pos = []
    for c in cart:
        s = max(0.0, min(1.0, (c - 1.3) / 0.5))
        pos.append([1.5 + traj_gain * 0.12 * s, traj_gain * 0.01 * math.sin(math.pi * s),
                    -0.2 - traj_gain * 0.01 * math.sin(2 * math.pi * s) + traj_gain * 0.03 * s])
    sweep_block = (f"sweep: {{x_m: {flow(xs)}, force_n: {flow(sw)}}}" if sweep
                   else "sweep: {x_m: [], force_n: []}")
    return (f"format: soilbin_pass_signals\nversion: 1\nlabel: {label}\n"
            f"description: \"synthetic {label}\"\n"
            f"hp: {{x_m: {flow(xs)}, cpr_pa: {flow(hp)}}}\n{sweep_block}\nvp:\n" + "\n".join(vp) + "\n"
            f"trajectory:\n  cart_x_m: {flow(cart)}\n  position_m: ["
            + ", ".join(flow(p) for p in pos) + "]\n")


def metrics_yaml(vid, indent):
    return "".join(f"{indent}- {{name: {n}, measured: {m:.6g}, simulated: {s!r}, error: {e!r}, unit: \"{u}\", "
                   f"window: \"{'steady' if 'rel_error' in n else 'whole'}\"}}\n"
                   for n, (m, s, e, u) in TABLE4[vid].items())


def ledger_yaml():
    out = "format: soilbin_model_ledger\nversion: 1\nversions:\n"
    for vid, parent, eff in (("v0", "", "[]"),
                             ("v1", "v0", "[{name: depth_compaction, params: {density_gradient_per_m: 0.82}}]")):
        out += (f"  - id: {vid}\n    parent: \"{parent}\"\n    description: \"{DESCRIPTIONS[vid]}\"\n"
                f"    dem_evaluations: 3\n    effects: {eff}\n    base_params: {{}}\n    metrics:\n")
        out += metrics_yaml(vid, "      ")
    return out


def comparison_yaml(vid, scale, attribution):
    names, groups = [], []
    for g in ("hp_cpr", "sweep"):
        for w in ["ramp", "steady", "end_wall"] + [f"bin_{i:02d}" for i in range(6)]:
            names.append(f"{g}/{w}")
            groups.append(g)
    names += [f"vp_cpr/band_{i:02d}" for i in range(4)]
    groups += ["vp_cpr"] * 4
    for ph in ("approach", "push", "side", "fall_back"):
        for ax in "xyz":
            names.append(f"trajectory/{ph}/{ax}")
            groups.append("trajectory")
    values = [scale * 0.2 * math.sin(1.3 * i + 0.4) for i in range(len(names))]
    values[-4] = 1e-07  # yaml-cpp writes small numbers so (PyYAML alone reads them as strings)
    valid = ["false" if n.startswith("trajectory/fall_back") else "true" for n in names]
    out = (f"format: soilbin_comparison\nversion: 1\nmodel_version: \"{vid}\"\nmetrics:\n"
           + metrics_yaml(vid, "  ")
           + "  - {name: hp_cpr/steady, measured: 1.0e+6, simulated: 8.1e+5, error: -19.0, unit: \"Pa\", "
             "window: \"steady\"}\n"
           + f"residual:\n  names: [{', '.join(names)}]\n  groups: [{', '.join(groups)}]\n"
           + f"  value: {flow(values)}\n  valid: [{', '.join(valid)}]\n"
           + "phases_m: {start: 1.0, approach_end: 1.3, push_end: 1.8, side_end: 2.0, end: .nan}\n")
    if attribution:
        out += ("attribution:\n  verdict: partly explained\n"
                "  summary: \"depth_compaction explains 71 % of the residual; vp_cpr keeps a remainder.\"\n"
                "  residual_chi2: 812.0\n  remainder_chi2: 61.5\n  dof: 31\n  ranking:\n"
                "    - {effect: depth_compaction, parameter: density_gradient_per_m, score: 577.3, "
                "confidence: 0.9999, fraction_alone: 0.711, fraction_joint: 0.69, amplitude: 0.81, "
                "significant: true, detectable: true, ambiguous_with: [], threshold: 12.4}\n"
                "    - {effect: soil_tool_adhesion, parameter: adhesion_pa, score: 3.2, confidence: 0.926, "
                "fraction_alone: 0.004, fraction_joint: 0.0, amplitude: 0.0, significant: false, "
                "detectable: true, ambiguous_with: [capillary_cohesion], threshold: 12.4}\n"
                "  unexplained:\n"
                "    - {group: vp_cpr, chi2: 40.1, share: 0.652, worst_component: vp_cpr/band_03, "
                "worst_sigma: -4.7}\n"
                f"  remainder: {flow(values)}\n")
    return out


SELECTION_YAML = """format: soilbin_selection
version: 1
components: 31
penalty_per_parameter: 3.434
effect_beats_baseline: true
ambiguous: false
chosen: depth_compaction
verdict: "calibrated fit (bic, 31 components): depth_compaction (density_gradient_per_m = 0.82) 97.6 %; baseline 2.4 %. depth_compaction is added: odds 40.7 against the baseline."
models:
  - {model: depth_compaction, parameter: density_gradient_per_m, value: 0.82, chi2: 25.1, ic: 28.53, probability: 0.976, evaluations: 6, failed: ""}
  - {model: baseline, parameter: "", value: 0, chi2: 35.94, ic: 35.94, probability: 0.024, evaluations: 0, failed: ""}
differences:
  - {component: sweep/steady, sigma: 2.5}
"""


def write_run(root, sweep=True):
    os.makedirs(os.path.join(root, "signals"))
    os.makedirs(os.path.join(root, "comparison"))
    files = {"ledger.yaml": ledger_yaml(),
             "signals/measured.yaml": signals_yaml("measured", 1.0, 0.0, 1.0, sweep),
             "signals/v0.yaml": signals_yaml("v0", 0.81, -1.2, 0.8, sweep),
             "signals/v1.yaml": signals_yaml("v1", 0.97, -0.1, 0.97, sweep),
             "comparison/v0.yaml": comparison_yaml("v0", 1.0, True),
             "comparison/v1.yaml": comparison_yaml("v1", 0.15, False),
             "selection.yaml": SELECTION_YAML}
    for name, content in files.items():
        with open(os.path.join(root, name), "w") as f:
            f.write(content)


def read(path):
    with open(path, encoding="utf-8") as f:
        return f.read()


def run_report(*args):
    return subprocess.run([PYTHON, SCRIPT, *args], capture_output=True, text=True, timeout=240)


class ReportOnAGoodRun(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="soilbin_report_test_")
        cls.run_dir = os.path.join(cls.tmp, "run")
        write_run(cls.run_dir)
        cls.out = os.path.join(cls.tmp, "out")
        cls.result = run_report(cls.run_dir, "--out", cls.out)
        index = os.path.join(cls.out, "index.html")
        cls.html = read(index) if os.path.isfile(index) else ""

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_exits_0_and_prints_the_index_path_last(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        self.assertEqual(self.result.stdout.strip().splitlines()[-1],
                         os.path.abspath(os.path.join(self.out, "index.html")))
        self.assertNotIn("Traceback", self.result.stderr)

    def test_every_png_is_referenced_exists_and_is_a_real_png(self):
        pngs = sorted(f for f in os.listdir(self.out) if f.endswith(".png"))
        referenced = sorted(set(re.findall(r'<img src="([^"]+)"', self.html)))
        self.assertEqual(pngs, referenced)
        for name in ["hp_cpr.png", "sweep_force.png", "vp_cpr.png", "trajectory.png", "residual_map.png",
                     "residual_bars.png", "effect_ranking.png", "error_history.png"]:
            self.assertIn(name, pngs)
        for name in pngs:
            path = os.path.join(self.out, name)
            self.assertGreater(os.path.getsize(path), 5 * 1024, name)
            with open(path, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n", name)

    def test_table4_numbers_equal_the_input(self):
        for vid, rows in TABLE4.items():
            for name, (measured, simulated, error, _) in rows.items():
                m = re.search(rf'<td data-metric="{name}" data-version="{vid}" data-error="([^"]+)" '
                              rf'data-measured="([^"]+)" data-simulated="([^"]+)"><b>([^<]+)</b>', self.html)
                self.assertIsNotNone(m, f"{vid} {name}")
                self.assertEqual(float(m.group(1)), error)
                self.assertEqual(float(m.group(2)), measured)
                self.assertEqual(float(m.group(3)), simulated)
                self.assertEqual(m.group(4), f"{error:.2f}")
        self.assertIn("r = 0.8740", self.html)
        self.assertIn("steady mean 1,000,000 / 810,000 Pa", self.html)
        # the text table on stdout carries the same numbers
        line = [l for l in self.result.stdout.splitlines() if l.startswith("sweep tool draught")][0]
        self.assertEqual(line.split()[-2:], ["95.07", "6.50"])

    def test_the_calibrated_fit_and_its_probabilities_are_shown(self):
        html = read(os.path.join(self.out, "index.html"))
        self.assertIn("Which effect is missing: calibrated fit", html)
        self.assertIn("depth_compaction is added: odds 40.7 against the baseline", html)
        self.assertIn("<td>97.6</td>", html)
        self.assertIn("sweep/steady (+2.5 σ)", html)

    def test_ranking_and_unexplained_are_shown(self):
        for s in ("partly explained", "depth_compaction", "soil_tool_adhesion", "capillary_cohesion",
                  "vp_cpr/band_03", "71.1", "65.2", "12.4"):
            self.assertIn(s, self.html)


class ReportSkipsAbsentSignals(unittest.TestCase):
    def test_no_sweep_gives_a_note_and_no_sweep_figure(self):
        with tempfile.TemporaryDirectory() as tmp:
            write_run(os.path.join(tmp, "run"), sweep=False)
            os.remove(os.path.join(tmp, "run", "comparison", "v1.yaml"))
            r = run_report(os.path.join(tmp, "run"))
            self.assertEqual(r.returncode, 0, r.stderr)
            out = os.path.join(tmp, "run", "report")
            html = read(os.path.join(out, "index.html"))
            self.assertIn("No sweep draught force vs displacement (Fig. 16) signal in the pass set", html)
            self.assertIn("v1: no comparison/v1.yaml", html)
            self.assertFalse(os.path.exists(os.path.join(out, "sweep_force.png")))
            self.assertTrue(os.path.exists(os.path.join(out, "hp_cpr.png")))

    def test_a_left_out_trajectory_is_said_where_the_trajectory_is_shown(self):
        with tempfile.TemporaryDirectory() as tmp:
            write_run(os.path.join(tmp, "run"))
            measured = os.path.join(tmp, "run", "signals", "measured.yaml")
            text = read(measured)
            text = text[:text.index("trajectory:")] + (
                'trajectory:\n  cart_x_m: []\n  position_m: []\n'
                '  left_out: ["no final rest: the recording ends moving, end velocity is unconstrained"]\n')
            with open(measured, "w") as f:
                f.write(text)
            r = run_report(os.path.join(tmp, "run"))
            self.assertEqual(r.returncode, 0, r.stderr)
            html = read(os.path.join(tmp, "run", "report", "index.html"))
            self.assertIn("The measured sensor trajectory is left out of the comparison", html)
            self.assertIn("no final rest: the recording ends moving", html)
            self.assertIn("Trajectory error, both ways", html)
            self.assertIn("left out of the comparison", r.stderr)


class BadInputIsAClearError(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="soilbin_report_bad_")
        self.run_dir = os.path.join(self.tmp, "run")
        write_run(self.run_dir)

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def edit(self, name, old, new):
        path = os.path.join(self.run_dir, name)
        content = read(path)
        self.assertIn(old, content)
        with open(path, "w") as f:
            f.write(content.replace(old, new, 1))

    def expect_error(self, named, what, run_dir=None):
        r = run_report(run_dir or self.run_dir, "--out", os.path.join(self.tmp, "out"))
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
        self.assertIn(named, r.stderr)
        self.assertIn(what, r.stderr)
        self.assertNotIn("Traceback", r.stderr)

    def test_missing_run_dir(self):
        self.expect_error(os.path.join(self.tmp, "nowhere"), "run directory not found",
                          os.path.join(self.tmp, "nowhere"))

    def test_missing_ledger(self):
        os.remove(os.path.join(self.run_dir, "ledger.yaml"))
        self.expect_error("ledger.yaml", "file not found")

    def test_wrong_format_field(self):
        self.edit("ledger.yaml", "format: soilbin_model_ledger", "format: soilbin_truth_run")
        self.expect_error("ledger.yaml", "format is 'soilbin_truth_run'")

    def test_wrong_version_field(self):
        self.edit("comparison/v0.yaml", "version: 1", "version: 2")
        self.expect_error(os.path.join("comparison", "v0.yaml"), "version is 2")

    def test_version_without_its_signals_file(self):
        os.remove(os.path.join(self.run_dir, "signals", "v1.yaml"))
        self.expect_error(os.path.join("signals", "v1.yaml"), "file not found")

    def test_non_numeric_signal_value(self):
        self.edit("signals/measured.yaml", "cpr_pa: [0, ", "cpr_pa: [zero, ")
        self.expect_error(os.path.join("signals", "measured.yaml"), "hp.cpr_pa[0]: 'zero' is not a number")

    def test_non_numeric_metric(self):
        self.edit("ledger.yaml", "error: 19.0", "error: \"19 %\"")
        self.expect_error("ledger.yaml", "is not a number")

    def test_unequal_lengths(self):
        self.edit("signals/v0.yaml", "force_n: [0, ", "force_n: [")
        self.expect_error(os.path.join("signals", "v0.yaml"), "sweep: x_m has 61 values but force_n has 60")

    def test_broken_yaml(self):
        self.edit("comparison/v1.yaml", "metrics:\n", "metrics: [\n")
        self.expect_error(os.path.join("comparison", "v1.yaml"), "cannot be read as YAML")


if __name__ == "__main__":
    unittest.main(verbosity=2)
