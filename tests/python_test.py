"""The Python module sbs (python/, docs/python.md) against the `sbs` command: the same runs,
diagnostics, tables and batches; errors as sbs.RuleError and sbs.ScenarioError; Ctrl-C as
KeyboardInterrupt with nothing half-written. Run by ctest (tests/python.cmake) with Debian's
python3, PYTHONPATH at build/python, SBS_EXE the built `sbs` and SBS_SOURCE_DIR the clone."""
import csv
import io
import json
import math
import os
import signal
import subprocess
import sys
import time

import pytest

import sbs

SRC = os.environ["SBS_SOURCE_DIR"]
EXE = os.environ["SBS_EXE"]
PAPER = os.path.join(SRC, "rules", "yamada-saito.sbs")


def cli(*args, check=True):
    p = subprocess.run([EXE, *args], capture_output=True, text=True)
    if check and p.returncode not in (0, 1):
        raise AssertionError(f"sbs {' '.join(args)} exited {p.returncode}: {p.stderr}")
    return p


def test_a_run_has_the_trace_summary_and_plot_of_sbs_run(tmp_path):
    trace, svg = tmp_path / "t.csv", tmp_path / "t.svg"
    shell = cli("run", PAPER, "--scenario", "s1", "--seed", "7", "--time", "30", "--trace", str(trace), "--svg", str(svg))
    run = sbs.run(PAPER, "s1", seed=7, time=30)
    assert run.trace_csv == trace.read_text()
    # field by field: the array holds the CSV's values
    rows = list(csv.DictReader(io.StringIO(trace.read_text())))
    a = run.trace_array
    assert len(a) == len(rows) > 100
    for i, row in enumerate(rows):
        for name, text in row.items():
            v = a[name][i]
            if a.dtype[name].kind == "f":
                assert (math.isnan(v) and text == "") or v == float(text), (i, name)
            elif a.dtype[name].kind == "b":
                assert v == (text == "1"), (i, name)
            else:
                assert v == text, (i, name)
    assert str(run.summary) == shell.stdout
    assert run.summary["seed"] == 7 and 0 < run.summary["end_s"] <= 30
    assert run._repr_svg_() == svg.read_text()


def test_a_run_is_the_same_for_any_number_of_threads():
    one = sbs.run(PAPER, "s2", seed=3, time=20, jobs=1)
    two = sbs.run(PAPER, "s2", seed=3, time=20, jobs=2)
    assert one.trace_csv == two.trace_csv and str(one.summary) == str(two.summary)


def test_the_trace_is_a_dataframe_with_pandas():
    pandas = pytest.importorskip("pandas")
    run = sbs.run(PAPER, "s1", seed=1, time=5)
    df = run.trace
    assert isinstance(df, pandas.DataFrame)
    shell = pandas.read_csv(io.StringIO(run.trace_csv), keep_default_na=False)
    assert list(df.columns) == list(shell.columns)
    assert (df["x"].to_numpy() == shell["x"].to_numpy()).all()
    assert (df["situation"].to_numpy() == shell["situation"].to_numpy()).all()


# The paper's file with one error: a duration in parsecs.
BROKEN = open(PAPER).read().replace("drive(60 mm/s, 60 mm/s) for 100 ms", "drive(60 mm/s, 60 mm/s) for 100 parsecs", 1)
BROKEN_LINE = next(i + 1 for i, line in enumerate(BROKEN.splitlines()) if "parsecs" in line)


@pytest.mark.parametrize("name", ["paper", "broken", "missing", "steady"])
def test_check_gives_the_diagnostics_of_sbs_check_json(tmp_path, name):
    path = {"paper": PAPER, "steady": os.path.join(SRC, "rules", "steady-push.sbs"),
            "broken": str(tmp_path / "broken.sbs"), "missing": str(tmp_path / "missing.sbs")}[name]
    if name == "broken":
        (tmp_path / "broken.sbs").write_text(BROKEN)
    shell = cli("check", "--format", "json", path, check=False)
    assert shell.returncode == {"paper": 0, "steady": 0, "broken": 1, "missing": 2}[name], shell.stderr
    want = json.loads(shell.stdout)["diagnostics"]
    got = sbs.check(path)
    assert [d.raw for d in got] == want
    if name != "paper":
        assert got or name == "steady"
    if name == "broken":
        assert any(d.severity == "error" and d.line == BROKEN_LINE for d in got)


def test_check_takes_text():
    got = sbs.check(BROKEN)
    assert got and all(d.file == "<text>" for d in got) and got[0].severity == "error"


@pytest.mark.parametrize("name", ["paper", "missing"])
def test_lint_gives_the_findings_of_sbs_lint_json(tmp_path, name):
    path = PAPER if name == "paper" else str(tmp_path / "missing.sbs")
    shell = cli("lint", "--format", "json", path, check=False)
    assert [d.raw for d in sbs.lint(path)] == json.loads(shell.stdout)["diagnostics"]
    assert name == "paper" or sbs.lint(path)[0].code == "file"


def test_rules_table_and_explain_are_sbs_table_and_explain_json():
    rules = sbs.Rules(PAPER)
    assert "SBS-1" in rules.sets and "forward-object" in rules.states
    table = json.loads(cli("table", PAPER, "--set", "SBS-1", "--format", "json").stdout)
    assert rules.table("SBS-1") == table["sets"][0]
    state = "forward-object,left-light"
    shell = json.loads(cli("explain", PAPER, "--set", "SBS-1", "--state", state, "--format", "json").stdout)
    assert rules.explain("SBS-1", state) == shell
    assert rules.explain("SBS-1", ["forward-object", "left-light"]) == shell
    with pytest.raises(KeyError, match="no behavior set `SBS-9`"):
        rules.table("SBS-9")


def test_a_bad_rule_file_is_a_rule_error_with_its_diagnostics(tmp_path):
    (tmp_path / "broken.sbs").write_text(BROKEN)
    with pytest.raises(sbs.RuleError) as e:
        sbs.run(str(tmp_path / "broken.sbs"), "s1")
    assert e.value.diagnostics and e.value.diagnostics[0].severity == "error"
    assert f"broken.sbs:{BROKEN_LINE}:" in str(e.value)
    with pytest.raises(sbs.RuleError) as e:
        sbs.Rules(str(tmp_path / "missing.sbs"))
    assert [d.code for d in e.value.diagnostics] == ["file"]


def test_a_bad_scenario_key_is_a_scenario_error_with_the_key_and_place(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(f'include = "{SRC}/sim/scenarios/s1.toml"\n[physics]\nstep_s = -1\n')
    with pytest.raises(sbs.ScenarioError) as e:
        sbs.run(PAPER, str(bad))
    assert e.value.key == "physics.step_s" and e.value.file == str(bad) and e.value.line == 3, str(e.value)
    with pytest.raises(sbs.ScenarioError) as e:
        sbs.run(PAPER, "s1", physics={"no_such_key": 1})
    assert "no_such_key" in str(e.value)
    with pytest.raises(sbs.ScenarioError) as e:
        sbs.run(PAPER, "no-such-scenario")
    assert "looked for `no-such-scenario.toml`" in str(e.value)


def test_physics_sets_a_key_as_the_flag_does():
    shell = cli("run", PAPER, "--scenario", "s1", "--seed", "2", "--time", "15", "--physics", "heavy_box_mass_g=150")
    assert str(sbs.run(PAPER, "s1", seed=2, time=15, physics={"heavy_box_mass_g": 150}).summary) == shell.stdout


def test_experiment_gives_the_json_of_sbs_experiment(tmp_path):
    out = tmp_path / "e.json"
    cli("experiment", PAPER, "--situation", "S1", "--trials", "3", "--seed", "5", "--json", str(out))
    batch = sbs.experiment(PAPER, situation="S1", trials=3, seed=5, jobs=2)
    assert batch.json == json.loads(out.read_text())
    assert len(batch.trials) == 3 and len(batch.summary) == 1
    assert sbs.experiment(PAPER, situation="S1", trials=3, seed=5, jobs=1).json == batch.json


def test_compare_and_sweep_give_the_json_of_the_commands(tmp_path):
    steady = os.path.join(SRC, "rules", "steady-push.sbs")
    out = tmp_path / "c.json"
    cli("compare", PAPER, steady, "--situation", "S1", "--trials", "2", "--json", str(out))
    cmp = sbs.compare(PAPER, steady, situation="S1", trials=2)
    assert cmp.json == json.loads(out.read_text())
    assert len(cmp.trials) == 4
    out = tmp_path / "s.json"
    cli("sweep", PAPER, "--vary", "heavy_box_mass_g=80,160", "--situation", "S1", "--trials", "2", "--json", str(out))
    sw = sbs.sweep(PAPER, {"heavy_box_mass_g": [80, 160]}, situation="S1", trials=2)
    assert sw.json == json.loads(out.read_text())


LONG_BATCH = """
import sys, sbs
print("started", flush=True)
try:
    sbs.experiment(sys.argv[1], trials=500, jobs=2, json=sys.argv[2], csv=sys.argv[3])
except KeyboardInterrupt:
    print("KeyboardInterrupt", flush=True)
    sys.exit(3)
print("finished", flush=True)
"""


LONG_RUN = """
import sys, sbs
print("started", flush=True)
try:
    sbs.run(sys.argv[1], "s3", seed=1, time=10**6, paths=False)  # heavy boxes: hours of simulated time
except KeyboardInterrupt:
    print("KeyboardInterrupt", flush=True)
    sys.exit(3)
print("finished", flush=True)
"""


@pytest.mark.parametrize("script", ["batch", "run"])
def test_ctrl_c_raises_keyboard_interrupt_and_writes_nothing(tmp_path, script):
    out, table = tmp_path / "batch.json", tmp_path / "batch.csv"
    env = dict(os.environ)
    p = subprocess.Popen([sys.executable, "-c", {"batch": LONG_BATCH, "run": LONG_RUN}[script], PAPER, str(out),
                          str(table)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    assert p.stdout.readline() == "started\n"
    time.sleep(1)  # inside the batch (500 trials per situation: minutes) or the run
    assert p.poll() is None
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    try:
        stdout, stderr = p.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        p.kill()
        p.communicate()
        raise AssertionError("Ctrl-C did not end the batch within 60 s")
    # Promptly: each run ends at its next cycle (a generous bound on a loaded machine).
    assert time.monotonic() - sent < 20
    assert p.returncode == 3 and stdout == "KeyboardInterrupt\n", stderr
    assert sorted(os.listdir(tmp_path)) == []  # neither file, nor a temporary of one


SPINNER = """
import os, signal, sys, threading, sbs
state = {"running": False}

def spin():
    while not state["running"]:
        pass
    sum(range(10**7))  # Python work, which needs the lock
    print("spun during the batch" if state["running"] else "spun after it", flush=True)
    os.kill(os.getpid(), signal.SIGINT)  # then end the batch

threading.Thread(target=spin, daemon=True).start()
state["running"] = True
try:
    sbs.experiment(sys.argv[1], trials=500, jobs=1)
except KeyboardInterrupt:
    print("KeyboardInterrupt", flush=True)
state["running"] = False
"""


def test_other_python_threads_run_while_a_batch_runs():
    # Were the lock held through the batch, the spinner would wait for its end (minutes).
    p = subprocess.run([sys.executable, "-c", SPINNER, PAPER], capture_output=True, text=True, timeout=120)
    assert p.stdout == "spun during the batch\nKeyboardInterrupt\n", p.stderr


def test_values_out_of_range_and_unknown_names_are_refused_before_any_run():
    with pytest.raises(ValueError, match="time=-1"):
        sbs.experiment(PAPER, situation="S1", trials=2, time=-1)
    with pytest.raises(ValueError, match="trials=0"):
        sbs.experiment(PAPER, situation="S1", trials=0)
    with pytest.raises(ValueError, match="situation='S9'"):
        sbs.experiment(PAPER, situation="S9")
    with pytest.raises(ValueError, match="time=0"):
        sbs.run(PAPER, "s1", time=0)
    with pytest.raises(KeyError, match="no state `forward-objet`"):
        sbs.Rules(PAPER).explain("SBS-1", "forward-objet")
    with pytest.raises(ValueError, match="heavy_box_mas"):
        sbs.sweep(PAPER, {"heavy_box_mas": [90, 100]}, situation="S1", trials=1)
