"""The trace CSV (`sbs run --trace`, docs/runtime.md) as a numpy structured array: one field a
column, of the CSV's values: numbers as float64 (an empty pose as NaN), names as str, the
0/1 columns (M, T, the states, selected, pause) as bool."""
import csv
import io

_FLOATS = {"time", "x", "y", "heading", "command_left_mm_s", "command_right_mm_s"}
_NAMES = {"robot", "situation", "behavior", "action"}


def trace_array(text):
    import numpy  # here: `import sbs` needs no numpy until a trace is read

    rows = list(csv.reader(io.StringIO(text)))
    header, rows = rows[0], rows[1:]
    columns = list(zip(*rows)) if rows else [() for _ in header]
    fields, data = [], []
    for name, values in zip(header, columns):
        if name in _FLOATS:
            fields.append((name, "f8"))
            data.append([float(v) if v != "" else float("nan") for v in values])
        elif name in _NAMES:
            fields.append((name, f"U{max([len(v) for v in values] + [1])}"))
            data.append(list(values))
        else:
            fields.append((name, "?"))
            data.append([v == "1" for v in values])
    out = numpy.empty(len(rows), dtype=fields)
    for (name, _), values in zip(fields, data):
        out[name] = values
    return out
