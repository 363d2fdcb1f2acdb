"""scripts/render.py pixels: a render of part of a range equals that part of the whole range,
and the gl fast path writes what Blender's own save_render writes, dither included (within one
8-bit level, on fewer than 0.5 % of the values)."""
import json
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

ROOT = Path(__file__).resolve().parent.parent
SCRIPT = ROOT / "scripts" / "render.py"
pytestmark = pytest.mark.slow


def run(*args):
    return subprocess.run([sys.executable, str(SCRIPT), *map(str, args)], capture_output=True, text=True,
                          timeout=300)


def pixels(path):
    with Image.open(path) as img:
        return np.asarray(img.convert("RGBA"))


CHUNKS = [(preset, engine, camera) for preset in ("heliocentric", "geocentric", "solar_system")
          for engine in ("gl", "workbench") for camera in ("default",)]
CHUNKS += [("solar_system", "gl", "top"), ("solar_system", "gl", "mars")]


@pytest.mark.parametrize("preset, engine, camera", CHUNKS, ids=["-".join(c) for c in CHUNKS])
def test_a_chunk_renders_the_same_pixels_as_the_whole_range(tmp_path, preset, engine, camera):
    common = ["--preset", preset, "--engine", engine, "--camera", camera, "--resolution", "96x54"]
    whole, part = tmp_path / "whole", tmp_path / "part"
    r = run(*common, "--frames", "1-4", "--out", whole)
    assert r.returncode == 0, r.stderr[-2000:]
    r = run(*common, "--frames", "3-4", "--out", part)
    assert r.returncode == 0, r.stderr[-2000:]
    assert sorted(p.name for p in part.iterdir()) == ["frame_0003.png", "frame_0004.png"]
    differ = {}
    for name in ("frame_0003.png", "frame_0004.png"):
        a, b = pixels(whole / name), pixels(part / name)
        assert a.max() > 0                                    # something was drawn
        differ[name] = np.count_nonzero(a != b)
    assert differ == {"frame_0003.png": 0, "frame_0004.png": 0}, f"values that differ: {differ}"
    assert not np.array_equal(pixels(whole / "frame_0001.png"), pixels(whole / "frame_0004.png")) \
        or preset != "solar_system"                           # the frames do move (1 day apart)


def test_date_frame_moves_the_date_not_the_pixels(tmp_path):
    """--date D --date-frame 3 shows D at frame 3: frame 3 equals frame 1 of --date D."""
    common = ["--preset", "solar_system", "--resolution", "96x54", "--date", "2024-04-08T18:17:00Z"]
    r = run(*common, "--frames", "1", "--out", tmp_path / "a")
    assert r.returncode == 0, r.stderr[-2000:]
    r = run(*common, "--date-frame", "3", "--frames", "2-3", "--out", tmp_path / "b")
    assert r.returncode == 0, r.stderr[-2000:]
    assert np.array_equal(pixels(tmp_path / "a" / "frame_0001.png"), pixels(tmp_path / "b" / "frame_0003.png"))


COMPARE = textwrap.dedent("""
    import importlib.util, json, sys
    import numpy as np
    spec = importlib.util.spec_from_file_location("render_cli", sys.argv[1])
    R = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(R)
    import bpy
    from PIL import Image
    from gluniverse_addon import registration
    from gluniverse_addon.draw.engine import render_pixels
    registration.register()
    args = R.parser().parse_args(sys.argv[3:])
    R.check_args(args)
    R.check_gpu(args)
    scene = R.setup_scene(bpy, args)
    w, h = args.resolution
    depsgraph = scene.view_layers[0].depsgraph
    report = []
    for frame in args.frames:
        scene.frame_set(frame)
        px = render_pixels(scene, depsgraph, w, h)
        for dither in (0.0, 1.0):
            mine = R.linear_to_srgb8(px, R.blender_dither(w, h, dither)).astype(int)
            scene.render.dither_intensity = dither
            bpy.ops.render.render(scene=scene.name)
            path = f"{sys.argv[2]}/blender_{frame}_{dither}.png"
            bpy.data.images["Render Result"].save_render(path, scene=scene)
            theirs = np.asarray(Image.open(path).convert("RGBA")).astype(int)
            d = mine - theirs
            report.append({"frame": frame, "dither": dither, "max": int(np.abs(d).max()),
                           "share": float(np.count_nonzero(d) / d.size), "lit": int((theirs[..., :3] > 0).sum())})
    print("REPORT " + json.dumps(report))
    sys.stdout.flush()
    import os
    os._exit(0)
""")


@pytest.mark.parametrize("preset, camera", [("solar_system", "earth"), ("heliocentric", "default")])
def test_gl_fast_path_bytes_match_blenders_save_render(tmp_path, preset, camera):
    script = tmp_path / "compare.py"
    script.write_text(COMPARE)
    r = subprocess.run([sys.executable, str(script), str(SCRIPT), str(tmp_path), "--preset", preset,
                        "--camera", camera, "--frames", "1,5", "--resolution", "160x90", "--out", str(tmp_path)],
                       capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert r.returncode == 0, r.stderr[-3000:]
    report = json.loads(r.stdout.split("REPORT ", 1)[1].splitlines()[0])
    for row in report:
        assert row["lit"] > 500, row                       # a real picture, not a black frame
        assert row["max"] <= 1, row                        # within one level, dither or not
        assert row["share"] < 0.005, row                   # the same bytes almost everywhere (0.1 % seen)


SKY = textwrap.dedent("""
    import importlib.util, json, sys
    spec = importlib.util.spec_from_file_location("render_cli", sys.argv[1])
    R = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(R)
    import bpy
    from gluniverse_addon import registration
    registration.register()
    args = R.parser().parse_args(sys.argv[2:])
    R.check_args(args)
    scene = R.setup_scene(bpy, args)
    glu = scene.gl_universe
    names = ("show_orbits", "show_labels", "show_markers", "aa_samples", "star_brightness", "limiting_magnitude")
    print("SKY " + json.dumps({n: getattr(glu, n) for n in names if hasattr(glu, n)}))
    sys.stdout.flush()
    import os
    os._exit(0)
""")


def test_sky_flags_reach_the_scene_where_it_has_the_fields(tmp_path):
    script = tmp_path / "sky.py"
    script.write_text(SKY)
    r = subprocess.run([sys.executable, str(script), str(SCRIPT), "--preset", "solar_system", "--orbits",
                        "--labels", "--markers", "--samples", "4", "--star-brightness", "2.5",
                        "--limiting-magnitude", "7.5", "--out", str(tmp_path / "o")],
                       capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert r.returncode == 0, r.stderr[-3000:]
    got = json.loads(r.stdout.split("SKY ", 1)[1].splitlines()[0])
    wanted = {"show_orbits": True, "show_labels": True, "show_markers": True, "aa_samples": 4,
              "star_brightness": 2.5, "limiting_magnitude": 7.5}
    for name, value in wanted.items():
        if name in got:
            assert got[name] == pytest.approx(value), name
        else:                                               # not in the add-on yet: said, not silent
            assert f"scene.gl_universe.{name}" in r.stderr
