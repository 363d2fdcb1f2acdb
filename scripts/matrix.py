"""Run the test suite on several Blender releases (their bpy modules) and print one table.

    scripts/run matrix [--versions 4.2.23,4.5.15,5.0.1] [--install-only] [pytest args...]

Each version gets its own virtual environment under .venv-matrix/<major.minor>, made with
Python 3.11 and requirements.txt with only the bpy pin changed (so the other pins match the
main .venv). An environment whose stamp matches is reused. Without pytest arguments the run is
`-m "not slow"` (the subprocess suites take minutes per version). The table has one row per
version: passed, failed, errors, skipped, wall seconds up to pytest's summary, the process's exit status
and a note. A run whose process does not end by itself is a failure like a failed test: one that crashes
at interpreter exit (a signal: -11 is SIGSEGV) or hangs there (killed `grace_s` after its summary, exit
"hang"). The exit status is non-zero when a version failed to install, had failures or did not exit 0.
"""
import argparse
import os
import re
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DEFAULT_VERSIONS = ("4.2.23", "4.5.15", "5.0.1")
SUMMARY_KEYS = ("passed", "failed", "errors", "skipped")


def requirements_for(version):
    """requirements.txt text with the bpy pin replaced by `version`."""
    if not re.fullmatch(r"\d+\.\d+\.\d+", version):
        raise ValueError(f"version must look like 4.2.23, got {version!r}")
    text = (ROOT / "requirements.txt").read_text()
    out, seen = [], False
    for line in text.splitlines():
        if re.match(r"\s*bpy\s*==", line):
            line, seen = f"bpy=={version}", True
        out.append(line)
    if not seen:
        raise ValueError("requirements.txt has no bpy== pin to replace")
    return "\n".join(out) + "\n"


def ensure_env(version, log):
    """Create or reuse .venv-matrix/<major.minor>; return its python path."""
    env = ROOT / ".venv-matrix" / ".".join(version.split(".")[:2])
    py = env / "bin" / "python"
    reqs = requirements_for(version)
    stamp = env / ".requirements.stamp"
    if py.exists() and stamp.exists() and stamp.read_text() == reqs:
        return py
    base = os.environ.get("PYTHON", "python3.11")
    subprocess.run([base, "-m", "venv", str(env)], check=True, stdout=log, stderr=log)
    req_file = env / "requirements.txt"
    req_file.write_text(reqs)
    subprocess.run([str(py), "-m", "pip", "install", "-q", "--upgrade", "pip"], stdout=log, stderr=log)
    subprocess.run([str(py), "-m", "pip", "install", "-q", "-r", str(req_file)], check=True,
                   stdout=log, stderr=log)
    stamp.write_text(reqs)
    return py


SUMMARY = re.compile(r"^=*\s*(\d+ (passed|failed|errors?|skipped|deselected)|no tests ran).* in [\d.]+s", re.M)


def parse_summary(text):
    """Counts from pytest's last summary line ('3 passed, 1 skipped in 2.0s')."""
    counts = dict.fromkeys(SUMMARY_KEYS, 0)
    lines = [ln for ln in text.splitlines() if SUMMARY.search(ln)]
    if not lines:
        return counts
    for n, key in re.findall(r"(\d+) (passed|failed|errors?|skipped)", lines[-1]):
        counts["errors" if key.startswith("error") else key] = int(n)
    return counts


def run_suite(py, pytest_args, log_path, *, timeout_s=3600.0, grace_s=30.0):
    """Run pytest with interpreter `py` from the repository root, output into log_path.

    Returns (counts, seconds, exit, note): exit is pytest's exit status, or "hang" when the process
    was still running `grace_s` after its summary line (note "killed after summary (exit hang)"), or
    "timeout" past `timeout_s`.
    """
    start = time.monotonic()
    note, summary_at = "", None
    with open(log_path, "w") as log:
        proc = subprocess.Popen([str(py), "-m", "pytest", "-q", *pytest_args], cwd=ROOT,
                                stdout=log, stderr=subprocess.STDOUT)
        while proc.poll() is None:
            time.sleep(2.0)
            now = time.monotonic()
            if summary_at is None and SUMMARY.search(Path(log_path).read_text(errors="replace")):
                summary_at = now
            if summary_at is not None and now - summary_at > grace_s:
                note = "killed after summary (exit hang)"
            elif now - start > timeout_s:
                note = "timeout"
            else:
                continue
            proc.kill()
            proc.wait()
    seconds = (summary_at or time.monotonic()) - start
    output = Path(log_path).read_text(errors="replace")
    if note:
        status = "hang" if note.startswith("killed") else "timeout"
    else:
        status = proc.returncode
        if status not in (0, 1):
            note = f"exit status {status} after summary" if SUMMARY.search(output) else f"exit status {status}"
    return parse_summary(output), seconds, status, note


def passed(counts, status):
    """A version passes when its tests ran without failures or errors and its process exited 0 by itself."""
    return counts["failed"] == 0 and counts["errors"] == 0 and counts["passed"] > 0 and status == 0


def format_table(rows):
    """Markdown table: version | passed | failed | errors | skipped | seconds | exit | note.
    rows: (version, counts or None (not installed), seconds, exit status, note)."""
    lines = ["| Blender (bpy) | passed | failed | errors | skipped | seconds | exit | note |",
             "|---|---:|---:|---:|---:|---:|---:|---|"]
    for version, counts, seconds, status, note in rows:
        if counts is None:
            lines.append(f"| {version} | install failed | | | | | | {note} |")
        else:
            cells = " | ".join(str(counts[k]) for k in SUMMARY_KEYS)
            lines.append(f"| {version} | {cells} | {seconds:.0f} | {status} | {note} |")
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--versions", default=",".join(DEFAULT_VERSIONS),
                        help="comma-separated bpy versions (default: %(default)s)")
    parser.add_argument("--install-only", action="store_true", help="create the environments and stop")
    args, pytest_args = parser.parse_known_args(argv)
    if not pytest_args:
        pytest_args = ["-m", "not slow"]
    versions = [v.strip() for v in args.versions.split(",") if v.strip()]
    logs = ROOT / ".venv-matrix" / "logs"
    logs.mkdir(parents=True, exist_ok=True)
    rows, ok = [], True
    for version in versions:
        with open(logs / f"install-{version}.log", "w") as log:
            try:
                py = ensure_env(version, log)
            except (subprocess.CalledProcessError, OSError) as exc:
                print(f"matrix: bpy {version} did not install ({exc}); see {log.name}", file=sys.stderr)
                rows.append((version, None, 0.0, "", f"see {log.name}"))
                ok = False
                continue
        if args.install_only:
            print(f"matrix: bpy {version} ready at {py}")
            continue
        print(f"matrix: running pytest {' '.join(pytest_args)} on bpy {version} ...", file=sys.stderr, flush=True)
        counts, seconds, status, note = run_suite(py, pytest_args, logs / f"pytest-{version}.log")
        ok = ok and passed(counts, status)
        rows.append((version, counts, seconds, status, note))
    if not args.install_only:
        print(format_table(rows))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
