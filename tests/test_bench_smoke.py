"""scripts/bench.py --smoke runs every section end to end (quick sizes, every timing once), writes its
report where it is told and nowhere else (no timing assertions: the numbers are the benchmark's business);
the dispatcher finds a new scripts/bench_*.py module's sections."""
import hashlib
import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SECTIONS = ("Lighting", "Kepler solvers", "Positions against JPL DE421", "Keyframes: keys per orbit",
            "Keyframes: the solar_system preset", "Keyframes: true scale, focus Earth", "Building the solar_system", "Building: true scale against compressed",
            "Tessellation", "Rendering", "Render engines: where a frame's time goes", "draw_scene(): CPU cost per call",
            "Per-frame matrices: pyglm against NumPy", "render.py --engine gl: frames per second")
PLOTS = {"bench_lighting.png", "bench_kepler.png", "bench_positions.png", "bench_keyframes.png", "bench_keys_solar.png",
         "bench_tessellation.png", "bench_rendering.png", "bench_engine.png"}


def _bench_module():
    spec = importlib.util.spec_from_file_location("glu_bench", ROOT / "scripts" / "bench.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _fingerprint():
    """Hashes of what a run with --write-docs would write: README.md, docs/benchmarks.md, docs/bench_*.png."""
    files = [ROOT / "README.md", ROOT / "docs" / "benchmarks.md", *sorted((ROOT / "docs").glob("bench_*.png"))]
    return {str(p): hashlib.sha256(p.read_bytes()).hexdigest() for p in files if p.is_file()}


def test_outputs_go_to_docs_and_readme_only_on_request():
    bench = _bench_module()
    out, readme = bench.output_plan(bench.parse_args(["--quick"]))
    assert ROOT / "docs" not in (out, *out.parents) and not readme        # a fresh scratch directory
    assert out.is_dir() and not any(out.iterdir())
    out.rmdir()
    assert bench.output_plan(bench.parse_args(["--quick", "--write-docs"])) == (ROOT / "docs", False)
    assert bench.output_plan(bench.parse_args(["--write-docs"])) == (ROOT / "docs", True)
    assert bench.output_plan(bench.parse_args(["--write-docs", "--no-readme"]))[1] is False
    assert bench.output_plan(bench.parse_args(["--write-docs", "--only", "bench_kepler"]))[1] is False


def test_sections_are_found_in_report_order_then_new_modules(tmp_path, monkeypatch):
    bench = _bench_module()
    (tmp_path / "bench_zz_probe.py").write_text("def bench_second(rep, quick, plot):\n    pass\n\n\n"
                                                "def bench_first_written_last(rep, quick, plot):\n    pass\n\n\n"
                                                "def helper():\n    pass\n")
    (tmp_path / "bench_zy_broken.py").write_text("raise ImportError('probe')\n")
    for own in bench.REPORT_ORDER:
        (tmp_path / f"{own}.py").symlink_to(ROOT / "scripts" / f"{own}.py")
    monkeypatch.setattr(bench, "SCRIPTS", tmp_path)
    monkeypatch.syspath_prepend(str(tmp_path))
    found = bench.sections()
    names = list(found)
    assert names[:5] == ["bench_lighting", "bench_kepler", "bench_positions", "bench_keys_per_orbit",
                         "bench_keys_solar"]
    assert names[-3:] == ["bench_zy_broken", "bench_second", "bench_first_written_last"]   # after the own
    assert found["bench_second"][1] is False and found["bench_kepler"][1] is True
    assert "helper" not in found and len(names) == 15
    with pytest.raises(ImportError, match="probe"):          # reported in its section by main()
        found["bench_zy_broken"][0](None, True, False)


@pytest.mark.slow
def test_bench_smoke_writes_every_section_into_its_out_dir_only(tmp_path):
    before = _fingerprint()
    run = subprocess.run([sys.executable, str(ROOT / "scripts" / "bench.py"), "--smoke", "--out", str(tmp_path)],
                         capture_output=True, text=True, timeout=1200)
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-4000:]
    report = (tmp_path / "benchmarks.md").read_text()
    for title in SECTIONS:
        assert f"## {title}" in report, title
    assert "**Default and why:**" in report and "OpenGL:" in report
    assert PLOTS <= {p.name for p in tmp_path.glob("bench_*.png")}          # plus those of bench_phenomena.py
    assert "not measured" not in report
    assert _fingerprint() == before                                        # README.md and docs/ untouched
