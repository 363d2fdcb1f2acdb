"""scripts/bench.py --quick runs end to end and writes its report (no timing assertions)."""
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_bench_quick_writes_report_and_plots(tmp_path):
    run = subprocess.run([sys.executable, str(ROOT / "scripts" / "bench.py"), "--quick", "--out", str(tmp_path),
                          "--no-readme"], capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-4000:]
    report = (tmp_path / "benchmarks.md").read_text()
    for title in ("Lighting", "Kepler solvers", "Positions against JPL DE421", "Keyframes", "Building the solar_system",
                  "Tessellation", "Rendering"):
        assert f"## {title}" in report
    assert "**Default and why:**" in report and "OpenGL:" in report
    assert len(list(tmp_path.glob("bench_*.png"))) == 6
