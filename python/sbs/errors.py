"""The exceptions of sbs: a rule file with errors, a scenario that cannot be run."""
import json
import re

# "FILE:LINE:COL: key 'robots[2].x_mm': message" (sim/scenario.hpp); the place may lack the column.
_PLACE = re.compile(r"^(?P<file>[^\n]*?):(?P<line>\d+)(?::(?P<column>\d+))?: (?P<rest>.*)$", re.S)
_KEY = re.compile(r"key '(?P<key>[^']+)'")


class Diagnostic:
    """One finding of `sbs check` or `sbs lint`: where (file, line, column: 1-based, 0 when the
    finding has no place), how bad (severity: "error", "warning", "note"), which kind (code, the
    bracketed code of the messages: "syntax", "dead-rule", ...), and what (message)."""

    __slots__ = ("file", "line", "column", "severity", "code", "message", "subject", "notes", "raw")

    def __init__(self, raw):
        self.raw = raw  #: the JSON object `--format json` writes for it
        self.file = raw.get("file", "")
        self.line = raw.get("line", 0)
        self.column = raw.get("column", 0)
        self.severity = raw.get("severity", "")
        self.code = raw.get("code", "")
        self.message = raw.get("message", "")
        self.subject = raw.get("subject", "")
        self.notes = raw.get("notes", [])

    def __eq__(self, other):
        return isinstance(other, Diagnostic) and self.raw == other.raw

    def __repr__(self):
        return (f"Diagnostic({self.file}:{self.line}:{self.column}: {self.severity}: "
                f"{self.message} [{self.code}])")

    __str__ = __repr__


def diagnostics_from_json(text):
    """The list of Diagnostic in a `{"diagnostics": [...]}` document."""
    return [Diagnostic(d) for d in json.loads(text)["diagnostics"]]


class RuleError(Exception):
    """A rule file that has errors or cannot be read. `diagnostics` lists every finding (as
    sbs.check gives them); str() is the report `sbs check` prints."""

    def __init__(self, text, diagnostics):
        super().__init__(text)
        self.diagnostics = diagnostics


class ScenarioError(Exception):
    """A scenario (or a physics= value, a scenario folder) that cannot be run: str() says
    where, as `sbs run` does; `file`, `line`, `column` and `key` (the TOML key, e.g.
    "robots[2].x_mm" or "physics.step_s") hold the place when the message names one, else None."""

    def __init__(self, text):
        super().__init__(text)
        self.file = self.line = self.column = self.key = None
        place = _PLACE.match(text)
        if place and not text.startswith("--"):
            self.file = place["file"]
            self.line = int(place["line"])
            self.column = int(place["column"]) if place["column"] else None
        key = _KEY.search(text)
        if key:
            self.key = key["key"]


def _rule_error(text, diagnostics_json):
    return RuleError(text, diagnostics_from_json(diagnostics_json))


def _scenario_error(text):
    return ScenarioError(text)
