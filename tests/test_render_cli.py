"""scripts/render.py: frames on disk, resumable, clear errors before any rendering."""
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
SCRIPT = ROOT / "scripts" / "render.py"
pytestmark = pytest.mark.slow


def run(*args, env=None, timeout=300):
    return subprocess.run([sys.executable, str(SCRIPT), *map(str, args)], capture_output=True, text=True,
                          timeout=timeout, env=env)


def error_lines(r):
    """stderr without the EGL driver's chatter."""
    return [line for line in r.stderr.splitlines() if line.strip() and not line.startswith("EGL Error")]


def test_renders_frames_and_resumes(tmp_path):
    out = tmp_path / "frames"
    r = run("--preset", "geocentric", "--frames", "1-2,5", "--resolution", "96x54", "--out", out)
    assert r.returncode == 0, r.stderr[-3000:]
    names = sorted(p.name for p in out.iterdir())
    assert names == ["frame_0001.png", "frame_0002.png", "frame_0005.png"]
    assert r.stdout.count("frame ") >= 3 and "rendered 3 frame(s)" in r.stdout
    from PIL import Image
    img = np.asarray(Image.open(out / "frame_0001.png"))
    assert img.shape[:2] == (54, 96) and img.max() > 200          # the Earth is lit
    (out / "frame_0002.png").unlink()
    r = run("--preset", "geocentric", "--frames", "1-2,5", "--resolution", "96x54", "--out", out, "--skip-existing")
    assert r.returncode == 0 and "rendered 1 frame(s)" in r.stdout and r.stdout.count("skipped") == 2
    assert not list(out.glob(".*tmp*"))


def test_blender_style_arguments_and_body_names_in_any_case(tmp_path):
    r = run("--", "--preset", "solar_system", "--frames", "3", "--resolution", "64x36", "--camera", "eaRTH",
            "--engine", "workbench", "--shading", "phong", "--out", tmp_path)
    assert r.returncode == 0, r.stderr[-3000:]
    assert (tmp_path / "frame_0003.png").exists()
    assert "camera Earth" in r.stdout                              # the canonical name comes back


def test_help_shows_the_defaults():
    r = run("--help")
    assert r.returncode == 0
    text = " ".join(r.stdout.split())
    for default in ("(default: heliocentric)", "(default: 1-4)", "(default: 1280x720)", "(default: gl)",
                    "(default: 1)", "(default: renders)", "default: 2024-04-08T18:17:00Z", "(default: blinn)"):
        assert default in text, default


HOSTILE = [
    (["--frames", "5-1"], "--frames"), (["--frames", ""], "--frames"), (["--frames", "1,,2"], "--frames"),
    (["--frames", "-3"], "--frames"), (["--frames", "1-99999999999999"], "--frames"),
    (["--frames", "1-1048575"], "--frames"), (["--frames", "1048574"], "--frames"),
    (["--resolution", "0x10"], "--resolution"), (["--resolution", "10x"], "--resolution"),
    (["--resolution", "70000x10"], "--resolution"),
    (["--engine", "povray"], "--engine"), (["--preset", "mars"], "--preset"),
    (["--preset", "solar_system", "--date", "someday"], "--date"),
    (["--preset", "solar_system", "--date", "9999-01-01T00:00:00Z"], "--date"),
    (["--preset", "heliocentric", "--date", "2024-04-08T18:17:00Z"], "--date"),
    (["--preset", "geocentric", "--date", "2024-04-08T18:17:00Z"], "--date"),
    (["--preset", "heliocentric", "--days-per-frame", "2"], "--days-per-frame"),
    (["--preset", "geocentric", "--days-per-frame", "2"], "--days-per-frame"),
    (["--preset", "solar_system", "--days-per-frame", "0"], "--days-per-frame"),
    (["--preset", "solar_system", "--days-per-frame", "-1"], "--days-per-frame"),
    (["--preset", "solar_system", "--days-per-frame", "nan"], "--days-per-frame"),
    (["--preset", "solar_system", "--days-per-frame", "inf"], "--days-per-frame"),
    (["--preset", "solar_system", "--days-per-frame", "1e-300"], "--days-per-frame"),
    (["--preset", "solar_system", "--days-per-frame", "1e9"], "--days-per-frame"),
    (["--date-frame", "2000000"], "--date-frame"), (["--date-frame", "1.5"], "--date-frame"),
    (["--preset", "solar_system", "--camera", "Vulcan"], "--camera"),
    (["--preset", "solar_system", "--camera", "Stars"], "--camera"),
    (["--preset", "solar_system", "--camera", "stars"], "--camera"),
    (["--preset", "heliocentric", "--camera", "Saturn"], "--camera"),
    (["--samples", "0"], "--samples"), (["--samples", "65"], "--samples"), (["--samples", "2.5"], "--samples"),
    (["--star-brightness", "0"], "--star-brightness"), (["--star-brightness", "nan"], "--star-brightness"),
    (["--limiting-magnitude", "12.5"], "--limiting-magnitude"),
    (["--limiting-magnitude", "-3"], "--limiting-magnitude"),
    (["--unknown-flag"], "unrecognized"),
]


@pytest.mark.parametrize("args, flag", HOSTILE, ids=[" ".join(a) or "empty" for a, _ in HOSTILE])
def test_bad_arguments_fail_with_one_line_before_anything_is_written(tmp_path, args, flag):
    r = run(*args, "--out", tmp_path / "never", timeout=60)
    assert r.returncode == 2, (r.returncode, r.stderr[-2000:])
    lines = error_lines(r)
    assert len(lines) == 1 and lines[0].startswith("render.py: ") and flag in lines[0], lines
    assert "Traceback" not in r.stderr and r.stdout == ""
    assert not (tmp_path / "never").exists()


def test_builder_refusals_are_one_line_too(tmp_path):
    r = run("--preset", "heliocentric", "--scale", "true", "--out", tmp_path / "never")
    assert r.returncode == 2, r.stderr[-2000:]
    lines = error_lines(r)
    assert len(lines) == 1 and "scale" in lines[0] and "Traceback" not in r.stderr
    assert not (tmp_path / "never").exists()


def test_a_frame_larger_than_the_gpu_texture_limit_is_refused(tmp_path):
    r = run("--engine", "gl", "--resolution", "65536x16", "--out", tmp_path / "never")
    assert r.returncode == 2, r.stderr[-2000:]
    lines = error_lines(r)
    assert len(lines) == 1 and "--resolution" in lines[0] and "maximum texture size" in lines[0], lines
    assert not (tmp_path / "never").exists()


@pytest.mark.parametrize("case", ["empty", "file", "under a file", "proc", "sys", "read-only"])
def test_unusable_output_directories_are_refused(tmp_path, request, case):
    plain = tmp_path / "plain"
    plain.write_text("a file")
    if case == "read-only":
        out = request.getfixturevalue("read_only_dir") / "sub"
    else:
        out = {"empty": "", "file": plain, "under a file": plain / "sub", "proc": "/proc/glu_render_x",
               "sys": "/sys/glu_render_x"}[case]
    before = sorted(p.name for p in tmp_path.rglob("*"))
    r = run("--frames", "1", "--resolution", "32x18", "--out", out, timeout=60)
    assert r.returncode == 2, (r.returncode, r.stderr[-2000:])
    lines = error_lines(r)
    assert len(lines) == 1 and lines[0].startswith("render.py: --out"), lines
    assert sorted(p.name for p in tmp_path.rglob("*")) == before
    assert plain.read_text() == "a file"


def test_eclipse_sets_the_date_and_aims_at_the_shadow(tmp_path):
    """--eclipse 2024-03-30: the nearest greatest eclipse is NASA's 2024-04-08 18:18:29 TD (18:17:20 UT);
    the frame's centre is the umbra on a sunlit globe (dark against the disc around it)."""
    from PIL import Image
    r = run("--preset", "solar_system", "--eclipse", "2024-03-30", "--frames", "1", "--resolution", "160x90",
            "--samples", "1", "--out", str(tmp_path))
    assert r.returncode == 0, r.stderr[-2000:]
    assert "greatest solar eclipse: 2024-04-08T18:17:2" in r.stdout
    img = np.asarray(Image.open(tmp_path / "frame_0001.png").convert("L"), dtype=np.float64)
    assert img[45, 80] < 0.7 * np.percentile(img[25:65, 50:110], 90)        # the umbra is ~2 px here
    for args in (["--preset", "heliocentric"], ["--preset", "solar_system", "--date", "2024-01-01"],
                 ["--preset", "solar_system", "--camera", "Mars"]):
        bad = run(*args, "--eclipse", "2024-04-08", "--out", str(tmp_path / "never"))
        assert bad.returncode == 2 and bad.stderr.count("\n") == 1 and "--eclipse" in bad.stderr
