"""sbs from Python: check and lint rule files, read their tables, run a world, run the paper's
batches, on the same libraries as the `sbs` command (docs/python.md).

    import sbs
    run = sbs.run("rules/yamada-saito.sbs", "s1", seed=1)
    print(run.summary)          # what `sbs run` prints
    run.trace                   # `sbs run --trace`'s rows: a DataFrame (numpy array without pandas)
"""
import json as _json
import os as _os

from .errors import Diagnostic, RuleError, ScenarioError, diagnostics_from_json as _diagnostics

# Installed as PREFIX/lib/python3*/dist-packages/sbs: the prefix's shipped scenarios, rules and
# robot models are found by name (sim/data_dir.hpp's $SBS_DATA_DIR) unless the user chose others.
_share = _os.path.normpath(_os.path.join(_os.path.dirname(__file__), "..", "..", "..", "..", "share", "sbs"))
if "SBS_DATA_DIR" not in _os.environ and _os.path.isfile(_os.path.join(_share, "scenarios", "s1.toml")):
    _os.environ["SBS_DATA_DIR"] = _share

from . import _core  # noqa: E402
from ._trace import trace_array as _trace_array  # noqa: E402

__all__ = ["check", "lint", "Rules", "run", "Run", "experiment", "compare", "sweep", "Batch",
           "Diagnostic", "RuleError", "ScenarioError"]


def _is_text(source):
    return isinstance(source, str) and ("\n" in source or source.lstrip().startswith("sbs "))


def check(source, *, model=None):
    """The diagnostics `sbs check --format json` gives for a file (a path) or for .sbs text
    (a string with a newline): a list of Diagnostic, [] for a clean file. `model` is a robot
    model's name or .toml file (default: each shipped model, as `sbs check`)."""
    if _is_text(source):
        return _diagnostics(_core.check_text(source, "<text>", model or ""))
    return _diagnostics(_core.check_file(_os.fspath(source), model or ""))


def lint(source, *, model=None, max_cubes=1000, budget=None):
    """The findings of `sbs lint --format json` (check, then dead rules, coverage gaps, unused
    names, ties and the robot's limits; the Khepera by default), as a list of Diagnostic."""
    if budget is None:
        budget = _core.default_lint_budget()
    if _is_text(source):
        text = _core.lint_text(source, "<text>", model or "", max_cubes, float(budget))
    else:
        text = _core.lint_file(_os.fspath(source), model or "", max_cubes, float(budget))
    return _diagnostics(text)


class Rules:
    """A compiled rule file; raises RuleError (with the diagnostics) when it has errors.
    sets, states, situations, behaviors: the names it declares."""

    def __init__(self, path):
        self._core = path._core if isinstance(path, Rules) else _core.Rules(_os.fspath(path))

    path = property(lambda self: self._core.path)
    source = property(lambda self: self._core.source)
    sets = property(lambda self: self._core.sets)
    states = property(lambda self: self._core.states)
    situations = property(lambda self: self._core.situations)
    behaviors = property(lambda self: self._core.behaviors)

    def table(self, set):
        """The compiled decision table of one behavior set, as `sbs table --format json` gives
        it: name, members in precedence order, rows (conditions -> behavior -> action)."""
        return _json.loads(self._core.table_json(set))

    def explain(self, set, state):
        """One decision of `set` when the states in `state` (names, a list or a comma-separated
        string) are true and the rest false, as `sbs explain --format json`: the applicable
        behaviors ranked, the winner and why each other one lost."""
        if isinstance(state, str):
            state = [s.strip() for s in state.split(",") if s.strip()]
        return _json.loads(self._core.explain_json(set, list(state)))

    def __repr__(self):
        return f"sbs.Rules({self.path!r})"


def _time(time):
    """time= (s) as the flags' --time: None for the scenario's, else greater than 0."""
    if time is None:
        return 0.0
    if not float(time) > 0:
        raise ValueError(f"time={time}: give a run length greater than 0 s")
    return float(time)


def _rules(rules):
    return rules if isinstance(rules, Rules) else Rules(rules)


def _toml(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml(v) for v in value) + "]"
    return str(value)


def _physics(physics):
    """physics={key: value} as --physics KEY=VALUE pairs, values as TOML text."""
    return [(str(k), _toml(v)) for k, v in (physics or {}).items()]


def _records(rows):
    """A list of dicts as a DataFrame when pandas is installed, else as it is."""
    try:
        import pandas
    except ImportError:
        return rows
    return pandas.json_normalize(rows) if rows else pandas.DataFrame()


class Summary(dict):
    """How a run ended (success, success_s, end_s, boxes_at_goal, robots, ...); str() is the
    summary `sbs run` prints."""

    def __init__(self, data, text):
        super().__init__(data)
        self.text = text

    def __str__(self):
        return self.text


class Run:
    """A finished run (sbs.run). trace: one row per robot per cycle, the columns and values of
    `sbs run --trace` (a pandas DataFrame, or the numpy structured array without pandas;
    trace_array is always the array). summary: a Summary. In Jupyter it shows as the plot
    `sbs run --svg` draws."""

    def __init__(self, core):
        self._core = core
        self._array = None
        self.summary = Summary(_json.loads(core.summary_json), core.summary_text(False))

    seed = property(lambda self: self._core.seed)

    @property
    def trace_csv(self):
        """The trace as the CSV text `sbs run --trace` writes."""
        return self._core.trace_csv

    @property
    def trace_array(self):
        if self._array is None:
            self._array = _trace_array(self._core.trace_csv)
        return self._array

    @property
    def trace(self):
        try:
            import pandas
        except ImportError:
            return self.trace_array
        return pandas.DataFrame(self.trace_array)

    def svg(self, window=None):
        """The trajectory plot `sbs run --svg` writes (`window`: --window S, seconds)."""
        return self._core.svg(float(window or 0))

    def _repr_svg_(self):
        return self.svg()

    def __repr__(self):
        return f"<sbs.Run {self.summary.text.splitlines()[0]}>"


def run(rules, scenario, seed=None, time=None, physics=None, jobs=0, paths=True):
    """Runs `rules` (a path or Rules) on `scenario` (a TOML file or a shipped one's name: "s1",
    "e-puck/s1") as `sbs run FILE --scenario SCEN` does: `seed` (default the scenario's),
    `time` (run length, s; default the scenario's limit), `physics` ({key: value}, each as
    --physics KEY=VALUE), `jobs` (threads, 0 = all cores: the same run for any number).
    `paths=False` keeps no paths (no plot). Ctrl-C raises KeyboardInterrupt."""
    r = _rules(rules)
    if seed is not None and not 0 <= int(seed) < 2**64:
        raise ValueError(f"seed={seed}: give 0 to 2^64-1")
    return Run(_core.run(r._core, _os.fspath(scenario), None if seed is None else int(seed),
                         _time(time), _physics(physics), int(jobs), bool(paths)))


def _number(text):
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def _csv_records(text):
    """CSV text as a DataFrame when pandas is installed, else as a list of dicts (numbers as numbers)."""
    import io
    try:
        import pandas
    except ImportError:
        import csv
        return [{k: _number(v) for k, v in row.items()} for row in csv.DictReader(io.StringIO(text))]
    return pandas.read_csv(io.StringIO(text))


class Batch:
    """A batch's results: json (the document --json writes, as a dict), trials (one record per
    run), summary (per situation; a sweep: per point, file and situation), table (the text the
    command prints), csv (what --csv writes). Records are DataFrames with pandas, else lists of
    dicts."""

    def __init__(self, texts, trials, summary, **extra):
        self.json = _json.loads(texts["json"])
        self.table = texts["table"]
        self.csv = texts["csv"]
        self.trials = trials(self)
        self.summary = summary(self)
        for k, v in extra.items():
            setattr(self, k, v(self))

    def __str__(self):
        return self.table

    def __repr__(self):
        return f"<sbs.Batch of {len(self.trials)} runs>"


def _outputs(**paths):
    return {k: _os.fspath(v) for k, v in paths.items() if v is not None}


def experiment(rules, situation="all", trials=30, seed=1, jobs=0, time=None, scenarios=None, physics=None,
               coverage=True, json=None, csv=None):
    """`sbs experiment`: `trials` random starts per situation (S1..S4, or all: all adds the 12
    changes) from base `seed`, on `jobs` threads (the same results for any number). trials: the
    rows of --csv; summary: the JSON's situations; transitions: its changes. json, csv: files to
    write as --json and --csv do (only when the batch is whole)."""
    r = _rules(rules)
    texts = _core.experiment(r._core, situation, int(trials), int(seed), int(jobs), _time(time),
                             _os.fspath(scenarios or ""), _physics(physics), bool(coverage),
                             _outputs(json=json, csv=csv))
    return Batch(texts, lambda b: _csv_records(b.csv), lambda b: _records(b.json["situations"]),
                 transitions=lambda b: _records(b.json["transitions"]))


def compare(a, b, situation="all", trials=30, seed=1, jobs=0, time=None, scenarios=None, physics=None,
            json=None, csv=None):
    """`sbs compare A B`: both rule files on the same worlds, paired trial by trial. trials: the
    rows of --csv (A's, then B's); summary: per situation the successes, B - A with its
    interval, the p-value and the verdict; changes: the changes of situation."""
    texts = _core.compare(_rules(a)._core, _rules(b)._core, situation, int(trials), int(seed), int(jobs),
                          _time(time), _os.fspath(scenarios or ""), _physics(physics),
                          _outputs(json=json, csv=csv))
    return Batch(texts, lambda x: _csv_records(x.csv), lambda x: _records(x.json["situations"]),
                 changes=lambda x: _records(x.json["changes"]))


def _vary(vary):
    if isinstance(vary, dict):
        out = []
        for k, v in vary.items():
            values = v if isinstance(v, str) else ",".join(_toml(x) for x in v)
            out.append(f"{k}={values}")
        return out
    return [vary] if isinstance(vary, str) else list(vary)


def sweep(rules, vary, physics=None, situation="all", trials=30, seed=1, jobs=0, time=None, scenarios=None,
          max_points=0, json=None, csv=None, svg=None):
    """`sbs sweep`: one rule file or a list of them on a grid of worlds. vary: {key: values} (a
    list, or "lo:hi:n"), one axis each. summary: the rows of --csv, one per point, file and
    situation; trials: the JSON's trial_results."""
    files = [rules] if isinstance(rules, (str, _os.PathLike, Rules)) else list(rules)
    texts = _core.sweep([_rules(f)._core for f in files], _vary(vary), _physics(physics), situation, int(trials),
                        int(seed), int(jobs), _time(time), _os.fspath(scenarios or ""), int(max_points),
                        _outputs(json=json, csv=csv, svg=svg))
    return Batch(texts, lambda b: _records(b.json["trial_results"]), lambda b: _csv_records(b.csv))
