"""scripts/render.py --projection / --fov / --tilt: dome masters and equirectangular frames from the command
line, the same camera for Cycles, a one-line refusal from EEVEE and Workbench."""
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
SCRIPT = ROOT / "scripts" / "render.py"
pytestmark = pytest.mark.slow


def run(*args, timeout=300):
    return subprocess.run([sys.executable, str(SCRIPT), *map(str, args)], capture_output=True, text=True,
                          timeout=timeout)


def _image(path):
    from PIL import Image
    return np.asarray(Image.open(path).convert("RGB"), dtype=np.float64)


@pytest.mark.parametrize("engine", ["gl", "cycles"])
def test_a_fisheye_frame_is_a_disc_with_the_aim_at_its_centre(tmp_path, engine):
    r = run("--preset", "heliocentric", "--frames", "1", "--resolution", "64x64", "--projection", "fisheye",
            "--fov", "180", "--engine", engine, "--samples", "4", "--out", tmp_path)
    assert r.returncode == 0, r.stderr[-3000:]
    img = _image(tmp_path / "frame_0001.png")
    assert img.shape == (64, 64, 3)
    corners = np.concatenate([img[:4, :4], img[:4, -4:], img[-4:, :4], img[-4:, -4:]]).reshape(-1, 3)
    assert corners.max() < 8                           # outside the 180 degree circle: nothing
    assert img[16:48, 16:48].max() > 200               # the default camera's view: the Sun and planets


def test_the_default_resolution_follows_the_projection():
    sys.path.insert(0, str(ROOT / "scripts"))
    try:
        import render
    finally:
        sys.path.remove(str(ROOT / "scripts"))
    for projection, size in (("perspective", (1280, 720)), ("fisheye", (1024, 1024)), ("equisolid", (1024, 1024)),
                             ("equirect", (2048, 1024))):
        args = render.parser().parse_args(["--projection", projection, "--out", "/tmp"])
        render.check_projection(args)
        render.check_args(args)
        assert args.resolution == size, projection
    args = render.parser().parse_args(["--projection", "fisheye", "--resolution", "300x200", "--out", "/tmp"])
    render.check_projection(args)
    render.check_args(args)
    assert args.resolution == (300, 200)


@pytest.mark.parametrize("args, flag", [
    (["--engine", "eevee", "--projection", "fisheye"], "--projection"),
    (["--engine", "workbench", "--projection", "equirect"], "--projection"),
    (["--projection", "fisheye", "--fov", "400"], "--fov"),
    (["--projection", "fisheye", "--fov", "5"], "--fov"),
    (["--projection", "fisheye", "--tilt", "100"], "--tilt"),
    (["--projection", "dome"], "--projection"),
])
def test_refusals_are_one_line_and_exit_2(tmp_path, args, flag):
    r = run(*args, "--out", tmp_path / "never", timeout=60)
    assert r.returncode == 2, (r.returncode, r.stderr[-2000:])
    lines = [line for line in r.stderr.splitlines() if line.strip() and not line.startswith("EGL Error")]
    assert len(lines) == 1 and flag in lines[0], lines
    assert not (tmp_path / "never").exists()
