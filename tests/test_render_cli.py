"""scripts/render.py: frames on disk, resumable, clear errors before any rendering."""
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
SCRIPT = ROOT / "scripts" / "render.py"


def run(*args):
    return subprocess.run([sys.executable, str(SCRIPT), *args], capture_output=True, text=True, timeout=300)


def test_renders_frames_and_resumes(tmp_path):
    out = tmp_path / "frames"
    r = run("--preset", "geocentric", "--frames", "1-2,5", "--resolution", "96x54", "--out", str(out))
    assert r.returncode == 0, r.stderr[-3000:]
    names = sorted(p.name for p in out.iterdir())
    assert names == ["frame_0001.png", "frame_0002.png", "frame_0005.png"]
    assert r.stdout.count("frame ") >= 3 and "rendered 3 frame(s)" in r.stdout
    from PIL import Image
    img = np.asarray(Image.open(out / "frame_0001.png"))
    assert img.shape[:2] == (54, 96) and img.max() > 200          # the Earth is lit
    (out / "frame_0002.png").unlink()
    r = run("--preset", "geocentric", "--frames", "1-2,5", "--resolution", "96x54", "--out", str(out), "--skip-existing")
    assert r.returncode == 0 and "rendered 1 frame(s)" in r.stdout and r.stdout.count("skipped") == 2
    assert not list(out.glob(".*tmp*"))


def test_blender_style_arguments_after_double_dash(tmp_path):
    r = run("--", "--preset", "solar_system", "--frames", "3", "--resolution", "64x36", "--camera", "Earth",
            "--engine", "workbench",
            "--shading", "phong", "--out", str(tmp_path))
    assert r.returncode == 0, r.stderr[-3000:]
    assert (tmp_path / "frame_0003.png").exists()


@pytest.mark.parametrize("args, message", [
    (["--frames", "5-1"], "--frames"), (["--resolution", "0x10"], "--resolution"),
    (["--engine", "povray"], "--engine"), (["--preset", "solar_system", "--date", "someday"], "date"),
    (["--preset", "heliocentric", "--days-per-frame", "2"], "--days-per-frame"),
    (["--preset", "solar_system", "--camera", "Vulcan"], "--camera"),
])
def test_bad_arguments_fail_before_rendering(tmp_path, args, message):
    r = run(*args, "--out", str(tmp_path / "never"))
    assert r.returncode != 0
    assert message in r.stderr + r.stdout
    assert not (tmp_path / "never").exists() or not any((tmp_path / "never").iterdir())
