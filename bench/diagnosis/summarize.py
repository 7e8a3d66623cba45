#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The table of bench/diagnosis/run.sh: per case what the diagnosis chose against the truth, and
the hit rate, the false-positive rate, the error reduction and the calibration of the printed
probability over the cases finished so far.

    bench/diagnosis/summarize.py WORK_DIR
"""
import os
import sys

import yaml

CASES = os.path.join(os.path.dirname(os.path.abspath(__file__)), "cases.txt")


def load(path):
    with open(path) as f:
        return yaml.safe_load(f)


def average_deviation(version):
    for m in version["metrics"]:
        if m["name"] == "average_deviation":
            return float(m["error"])
    return float("nan")


def main(work):
    rows, probs = [], []
    hits = tried = fp = controls = declared = 0
    reductions = []
    probs_detectable = []  # the controls, and the effect cases whose effect the diagnosis could see
    for line in open(CASES):
        if not line.strip() or line.startswith("#"):
            continue
        name, seed, kind, truth = line.split()[:4]
        case = os.path.join(work, name)
        if not os.path.isfile(os.path.join(case, "result.yaml")):
            rows.append((name, kind, truth, "not run", "", "", "", ""))
            continue
        sel = load(os.path.join(case, "run", "selection.yaml"))
        ranking = load(os.path.join(case, "run", "comparison", "v0.yaml"))["attribution"]["ranking"]
        not_detectable = {c["effect"] for c in ranking if not c.get("detectable", True)}
        ledger = load(os.path.join(case, "run", "ledger.yaml"))["versions"]
        truth_effects = [] if kind in ("control", "base") else [t.split(":")[0] for t in truth.split(";")]
        models = [m for m in sel["models"] if not m.get("failed")]
        best = models[0]
        chosen = sel.get("chosen") or ""
        dev = f"{average_deviation(ledger[0]):.1f}"
        if len(ledger) > 1:
            after = average_deviation(ledger[1])
            dev += f" -> {after:.1f}"
            reductions.append(100.0 * (after - average_deviation(ledger[0])) / average_deviation(ledger[0]))
        if kind == "effect":
            tried += 1
            hit = best["model"] == truth_effects[0] and chosen == truth_effects[0]
            hits += hit
            verdict = "hit" if hit else ("ambiguous" if sel.get("ambiguous") else "miss")
            if not hit and truth_effects[0] in not_detectable:
                verdict += ", declared not detectable"
                declared += 1
            probs.append((float(best["probability"]), best["model"] == truth_effects[0]))
            if truth_effects[0] not in not_detectable:
                probs_detectable.append(probs[-1])
        elif kind == "control":
            controls += 1
            fp += bool(chosen)
            verdict = "false positive" if chosen else "clean"
            probs.append((float(best["probability"]), best["model"] == "baseline"))
            probs_detectable.append(probs[-1])
        elif kind == "pair":
            top = [m["model"] for m in models[:3]]
            named = all(t in top for t in truth_effects)
            verdict = "both named in the top 3" if named else "not both named"
            verdict += " (" + ", ".join(f"{t}: " + ("added" if t == chosen else "not detectable" if t in not_detectable
                                                    else "not added") for t in truth_effects) + ")"
        else:  # base: a changed base parameter; with BASE=1 the catalog offers its recalibration
            wanted = f"base recalibration ({truth.split('=')[0]})"
            high = bool(chosen) and float(best["probability"]) >= 0.9
            if chosen == "base":
                verdict = "base recalibration found" if best["model"] == wanted else f"{best['model']}: another base parameter"
            elif chosen:
                verdict = f"attributed to {chosen}" + (" with high confidence" if high else "")
            else:
                verdict = "not attributed" + (": unexplained" if "Unexplained" in sel.get("verdict", "") else
                                              ": no missing effect" if "no missing effect" in sel.get("verdict", "") else "")
        top_text = ", ".join(f"{m['model']} {100 * float(m['probability']):.1f} %" for m in models[:3])
        rows.append((name, kind, truth, chosen or "-", top_text, verdict, dev, str(load(os.path.join(case, "result.yaml"))["wall_s"])))
    widths = [max(len(r[i]) for r in rows + [("case", "kind", "truth", "added", "calibrated fit (top 3)", "verdict", "avg dev %", "wall s")]) for i in range(8)]
    head = ("case", "kind", "truth", "added", "calibrated fit (top 3)", "verdict", "avg dev %", "wall s")
    print("  ".join(h.ljust(w) for h, w in zip(head, widths)))
    for r in rows:
        print("  ".join(c.ljust(w) for c, w in zip(r, widths)))
    print()
    print(f"right effect first and added: {hits} of {tried} single-effect cases; of the {tried - hits} misses, {declared} "
          "declared their effect not detectable here")
    print(f"false positives: {fp} of {controls} controls")
    if reductions:
        print("average deviation change where an effect was added: " + ", ".join(f"{x:+.0f} %" for x in reductions))
    for what, ps in (("", probs), (" (cases whose truth it could detect)", probs_detectable)):
        if not ps:
            continue
        brier = sum((p - float(ok)) ** 2 for p, ok in ps) / len(ps)
        mean_p = sum(p for p, _ in ps) / len(ps)
        rate = sum(ok for _, ok in ps) / len(ps)
        print(f"printed probability of the best model{what}: mean {mean_p:.3f}, hit rate {rate:.3f} over {len(ps)} "
              f"cases (Brier score {brier:.3f})")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
