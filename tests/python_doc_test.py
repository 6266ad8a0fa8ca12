"""docs/python.md's worked example, as it stands there: the first ```python block, run from
the clone with Debian's python3 (tests/python.cmake); it prints the run's summary and writes
its figures (PNG by matplotlib, the run's SVG)."""
import os
import subprocess
import sys

SRC = os.environ["SBS_SOURCE_DIR"]


def example():
    lines = open(os.path.join(SRC, "docs", "python.md")).read().splitlines()
    start = lines.index("```python") + 1
    return "\n".join(lines[start:lines.index("```", start)]) + "\n"


def test_the_worked_example_runs_and_draws(tmp_path):
    script = tmp_path / "example.py"
    script.write_text(example())
    out = tmp_path / "out"
    out.mkdir()
    p = subprocess.run([sys.executable, str(script), str(out)], cwd=SRC, capture_output=True, text=True, timeout=900)
    assert p.returncode == 0, p.stderr
    assert "diagnostics: 0\n" in p.stdout
    assert "scenario S1 seed 1: " in p.stdout
    assert "heavy_box_mass_g" in p.stdout and "verdict" in p.stdout
    for png in ("s1-paths.png", "s3-mass.png"):
        data = (out / png).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10000, png
    assert (out / "s1.svg").read_text().startswith("<svg") or "<svg" in (out / "s1.svg").read_text()[:200]
