"""scripts/matrix.py: the pins it installs and the pytest summaries it tabulates."""
import importlib.util
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def _matrix():
    spec = importlib.util.spec_from_file_location("matrix", ROOT / "scripts" / "matrix.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_only_the_bpy_pin_changes():
    m = _matrix()
    base = (ROOT / "requirements.txt").read_text().splitlines()
    got = m.requirements_for("4.2.23").splitlines()
    assert "bpy==4.2.23" in got
    assert [a for a, b in zip(base, got) if a != b] == [next(x for x in base if x.startswith("bpy=="))]
    with pytest.raises(ValueError, match="version"):
        m.requirements_for("4.2; rm -rf /")


@pytest.mark.parametrize("line,want", [
    ("12 passed, 3 skipped, 6 deselected in 11.33s", (12, 0, 0, 3)),
    ("1 failed, 40 passed, 2 errors in 3.0s", (40, 1, 2, 0)),
    ("==== 5 passed in 0.1s ====", (5, 0, 0, 0)),
    ("no tests ran in 0.01s", (0, 0, 0, 0)),
    ("31 failed, 461 passed in 109.80s\nRuntimeError: Error: render failed", (461, 31, 0, 0)),
])
def test_summary_line_counts(line, want):
    counts = _matrix().parse_summary("collected ...\n" + line + "\n")
    assert tuple(counts[k] for k in ("passed", "failed", "errors", "skipped")) == want


def test_table_has_a_row_per_version_with_its_exit_status():
    m = _matrix()
    table = m.format_table([("4.2.23", {"passed": 3, "failed": 1, "errors": 0, "skipped": 2}, 12.4, 1, ""),
                            ("4.5.15", {"passed": 3, "failed": 0, "errors": 0, "skipped": 0}, 5.0, "hang",
                             "killed after summary (exit hang)"),
                            ("5.0.1", None, 0.0, "", "see install-5.0.1.log")])
    lines = table.splitlines()
    assert lines[0].split("|")[7].strip() == "exit"
    assert lines[2] == "| 4.2.23 | 3 | 1 | 0 | 2 | 12 | 1 |  |"
    assert lines[3] == "| 4.5.15 | 3 | 0 | 0 | 0 | 5 | hang | killed after summary (exit hang) |"
    assert "install failed" in lines[4]


def test_an_exit_failure_fails_the_version():
    m = _matrix()
    clean = {"passed": 3, "failed": 0, "errors": 0, "skipped": 0}
    assert m.passed(clean, 0)
    for status in (-11, 139, "hang", "timeout", 1):
        assert not m.passed(clean, status), status
    assert not m.passed(dict(clean, failed=1), 0)
    assert not m.passed(dict(clean, passed=0), 0)


def _fake_run(tmp_path, script, grace_s):
    """run_suite on a stand-in 'python' running this shell script."""
    m = _matrix()
    fake = tmp_path / "python"
    fake.write_text("#!/bin/sh\n" + script)
    fake.chmod(0o755)
    return m, m.run_suite(fake, [], tmp_path / "log.txt", grace_s=grace_s)


def test_a_run_that_hangs_after_its_summary_is_killed_and_counted(tmp_path):
    """A stand-in 'python' that prints a pytest summary and then never exits."""
    m, (counts, seconds, status, note) = _fake_run(tmp_path, "echo '3 passed, 1 skipped in 0.50s'\nexec sleep 600\n",
                                                   1.0)
    assert (counts["passed"], counts["skipped"]) == (3, 1)
    assert status == "hang" and "killed after summary" in note and seconds < 30
    assert not m.passed(counts, status)


def test_a_run_that_crashes_after_its_summary_shows_the_signal(tmp_path):
    """A stand-in 'python' that prints a clean summary and then dies of SIGSEGV, as bpy 4.2 did at exit."""
    m, (counts, _, status, note) = _fake_run(tmp_path, "echo '3 passed in 0.50s'\nkill -SEGV $$\n", 5.0)
    assert counts["passed"] == 3 and counts["failed"] == 0
    assert status == -11 and note == "exit status -11 after summary"
    assert not m.passed(counts, status)
    assert "| -11 |" in m.format_table([("4.2.23", counts, 1.0, status, note)])
