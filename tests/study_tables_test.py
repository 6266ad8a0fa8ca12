#!/usr/bin/env python3
"""script/study-tables on a real, tiny sweep (three files, tyre_friction at two values, S1, 10
trials of 120 s: about a CPU second). The rewritten per-key table and table of paired
differences must hold the figures of the sweep's own text table (rates, interval ends, the
difference and its * where p < 0.05), the prose around them untouched; --check exits 1 before
the rewrite and 0 after; a missing JSON is exit 2 with the doc byte for byte as it was; on the
sweep's JSON with one p and one interval's end set, the * follows p < 0.05 and the figures are
the text table's rounded again, as docs/results.md writes them.

  study_tables_test.py --sbs build/sbs --source . --out build
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

FILES = ["rules/yamada-saito.sbs", "rules/experiments/yamada-saito-sbs1-only.sbs", "rules/steady-push.sbs"]
NAMES = {"A": "paper", "B": "SBS-1 only", "C": "steady-push"}
# a row of the sweep's text table: value, situation, file, trials, successes, rate, interval,
# median, then (not for A) the difference from A, its interval and p
ROW = re.compile(r"^\s*(\S+)\s+(S\d)\s+([A-Z])\s+(\d+)\s+(\d+)\s+([\d.]+)%\s+([\d.]+)% - ([\d.]+)%\s+\S+"
                 r"(?:\s+([+-][\d.]+) \[([+-][\d.]+), ([+-][\d.]+)\]\s+(\S+))?\s*$")
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print(f"FAIL: {what}")


def run(args, **kw):
    return subprocess.run(args, capture_output=True, text=True, **kw)


def doc_text(caption_key="tyre_friction"):
    return (f"# A study\n\nProse before, 12.3 (4-5).\n\nS1, {caption_key}:\n\n"
            "| wrong | header |\n| --- | --- |\n| 0.3 | 1.0 (0-2) |\n\nProse between.\n\n"
            "| situation | B - A (SBS-1 everywhere) | where |\n| --- | --- | --- |\n| S9 | +1.0 | nowhere |\n\n"
            "Prose after.\n")


def expected(rows):
    """The two tables as docs/results.md writes them, from the text table's figures."""
    key = ["| tyre_friction | " + " | ".join(f"{f} {NAMES[f]}" for f in NAMES) + " |", "| ---| ---| ---| --- |"]
    paired = ["| situation | B - A (SBS-1 everywhere) | where |", "| --- | --- | --- |"]
    for value in dict.fromkeys(r[0] for r in rows):
        cells = []
        for r in (r for r in rows if r[0] == value):
            cell = f"{r[5]} ({round(float(r[6]))}-{round(float(r[7]))})"
            if r[8] and float(r[11]) < 0.05:
                cell += f" {r[8]}*"
            cells.append(cell)
            if r[2] == "B":
                star = " *" if float(r[11]) < 0.05 else ""
                paired.append(f"| S1 | {r[8]} [{r[9]}, {r[10]}], p = {float(r[11]):.2g}{star} | tyre_friction = {value} |")
        key.append(f"| {value} | " + " | ".join(cells) + " |")
    return key, paired


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sbs", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    script = os.path.join(os.path.abspath(a.source), "script", "study-tables")
    tmp = tempfile.mkdtemp(prefix="study-tables-test.", dir=a.out)
    try:
        study = os.path.join(tmp, "study")
        os.mkdir(study)
        sweep = run([os.path.abspath(a.sbs), "sweep", *FILES, "--vary", "tyre_friction=0.3,0.5", "--situation", "S1",
                     "--trials", "10", "--time", "120", "--seed", "1", "--jobs", "1",
                     "--json", os.path.join(study, "tyre_friction-S1.json")], cwd=a.source)
        if sweep.returncode != 0:
            print(f"FAIL: sbs sweep exit {sweep.returncode}: {sweep.stderr}")
            return 1
        rows = [m.groups() for m in map(ROW.match, sweep.stdout.splitlines()) if m]
        check(len(rows) == 6, f"6 rows in the sweep's text table, not {len(rows)}:\n{sweep.stdout}")
        key, paired = expected(rows)
        doc = os.path.join(tmp, "results.md")
        with open(doc, "w") as f:
            f.write(doc_text())

        # (b) --check before: exit 1, naming the caption, the doc unchanged
        r = run([sys.executable, script, "--study", study, "--doc", doc, "--check"])
        check(r.returncode == 1, f"--check on wrong tables: exit 1, not {r.returncode} ({r.stderr})")
        check("'S1, tyre_friction:' differs" in r.stderr, f"--check names the caption: {r.stderr}")
        check(open(doc).read() == doc_text(), "--check wrote nothing")

        # (a) the rewrite: the text table's figures, the prose untouched
        r = run([sys.executable, script, "--study", study, "--doc", doc])
        check(r.returncode == 0, f"rewrite: exit 0, not {r.returncode} ({r.stderr})")
        text = open(doc).read()
        want = doc_text().replace("| wrong | header |\n| --- | --- |\n| 0.3 | 1.0 (0-2) |", "\n".join(key))
        want = want.replace("| situation | B - A (SBS-1 everywhere) | where |\n| --- | --- | --- |\n"
                            "| S9 | +1.0 | nowhere |", "\n".join(paired))
        check(text == want, f"the rewritten doc:\n{text}\nnot:\n{want}")
        check(re.search(r"S1 A paper .*shipped", r.stdout) is not None, f"a facts line for S1 A: {r.stdout}")
        check(not [n for n in os.listdir(tmp) if n.startswith(".")], "no temporary file left beside the doc")

        # (b) --check after: exit 0
        r = run([sys.executable, script, "--study", study, "--doc", doc, "--check"])
        check(r.returncode == 0, f"--check after the rewrite: exit 0, not {r.returncode} ({r.stderr})")

        # (c) a table whose JSON is missing: exit 2 naming it, the doc byte for byte as it was
        with open(doc, "a") as f:
            f.write("\nS1, wall_friction:\n\n| wall_friction | A paper |\n| --- | --- |\n")
        before = open(doc, "rb").read()
        with open(os.path.join(study, "tyre_friction-S1.json")) as f:
            data = json.load(f)
        data["points"][0]["situations"][0]["paired"][0]["p_value"] = 0.0001  # a table would change
        with open(os.path.join(study, "tyre_friction-S1.json"), "w") as f:
            json.dump(data, f)
        r = run([sys.executable, script, "--study", study, "--doc", doc])
        check(r.returncode == 2, f"missing JSON: exit 2, not {r.returncode}")
        check(os.path.join(study, "wall_friction-S1.json") in r.stderr and "'S1, wall_friction:'" in r.stderr,
              f"missing JSON: names the table and the file: {r.stderr}")
        check(open(doc, "rb").read() == before, "missing JSON: the doc left byte for byte")

        # the * rule, on the sweep's JSON with B's p at the first point either side of 0.05; and
        # the doc's rounding of the text table's figures (p 0.00145049 is 0.00145 there, an end
        # of 99.4886% is 99.5%, of 80.51% 80.5%: the doc writes 0.0014, 100 and 80)
        with open(doc, "w") as f:
            f.write(doc_text())
        b = next(r for r in rows if r[0] == "0.3" and r[2] == "B")
        for p, high, star, p_shown, high_shown in ((0.0499, 0.994886, True, "0.05", "100"),
                                                   (0.05, 0.96534781, False, "0.05", "96"),
                                                   (0.0014504910141113175, 0.8051, True, "0.0014", "80")):
            data["points"][0]["situations"][0]["paired"][0]["p_value"] = p
            data["points"][0]["situations"][0]["files"][1]["success_interval_95"][1] = high
            with open(os.path.join(study, "tyre_friction-S1.json"), "w") as f:
                json.dump(data, f)
            r = run([sys.executable, script, "--study", study, "--doc", doc])
            lines = open(doc).read().splitlines()
            cell = next(l for l in lines if l.startswith("| 0.3 |")).split(" | ")[2]
            want = f"{b[5]} ({round(float(b[6]))}-{high_shown})" + (f" {b[8]}*" if star else "")
            check(cell == want, f"p = {p}, interval's end {high}: B's cell '{cell}', not '{want}'")
            row = next(l for l in lines if l.startswith("| S1 |") and l.endswith("tyre_friction = 0.3 |"))
            want = f"| S1 | {b[8]} [{b[9]}, {b[10]}], p = {p_shown}{' *' if star else ''} | tyre_friction = 0.3 |"
            check(row == want, f"p = {p}: the paired row '{row}', not '{want}'")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    if failures:
        return 1
    print("study-tables: the tables of a real sweep, --check, a missing JSON and the * rule")
    return 0


if __name__ == "__main__":
    sys.exit(main())
