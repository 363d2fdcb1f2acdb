"""Textures: every body has one that Blender loads, 2:1 and non-trivial; the sky is the real sky;
regeneration is deterministic."""
import math
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "scripts"))

# Hipparcos (ESA 1997) J2000 positions, degrees: the catalogue coordinates of four named stars.
NAMED_STARS = {"Sirius": (101.28715533, -16.71611586), "Canopus": (95.98795782, -52.69566138),
               "Vega": (279.23473479, 38.78368896), "Polaris": (37.95456067, 89.26410897)}


def to_ecliptic(ra, dec):
    """Written out here, independently of make_textures: rotate about x by the J2000 obliquity."""
    e = math.radians(23.4392911)
    ra, dec = math.radians(ra), math.radians(dec)
    x, y, z = math.cos(dec) * math.cos(ra), math.cos(dec) * math.sin(ra), math.sin(dec)
    return (math.degrees(math.atan2(math.cos(e) * y + math.sin(e) * z, x)) % 360,
            math.degrees(math.asin(-math.sin(e) * y + math.cos(e) * z)))


@pytest.mark.bpy
def test_every_body_has_a_loadable_2_to_1_texture():
    import bpy
    from gluniverse_addon.scene import materials
    from gluniverse_addon.core import bodies
    names = [b.texture for b in bodies.load().values()] + ["stars.png"]
    for name in names:
        path = materials.texture_path(name)
        assert path is not None, name
        img = bpy.data.images.load(str(path))
        w, h = img.size
        assert w == 2 * h and w >= 1024, (name, img.size)
        px = np.empty(w * h * 4, dtype=np.float32)
        img.pixels.foreach_get(px)
        rgb = px.reshape(-1, 4)[:, :3]
        assert rgb.std() > 0.01, f"{name} is flat"


def test_named_stars_sit_at_their_catalogue_ecliptic_coordinates():
    from PIL import Image
    sky = np.asarray(Image.open(ROOT / "textures" / "stars.png").convert("L"), dtype=np.float64)
    h, w = sky.shape
    for name, (ra, dec) in NAMED_STARS.items():
        lon, lat = to_ecliptic(ra, dec)
        col, row = lon / 360 * w, (90 - lat) / 180 * h
        r0, c0 = int(row), int(col)
        rows = np.arange(max(0, r0 - 3), min(h, r0 + 4))
        cols = np.arange(c0 - 8, c0 + 9)                    # a dot is 1/cos(lat) pixels wide
        win = sky[rows][:, cols % w]
        assert win.max() >= 128, f"{name} should stand out"   # magnitude <= 2: at least half-bright
        bright = win >= 0.9 * win.max()
        rr, cc = np.nonzero(bright)
        peak_row, peak_col = rows[rr].mean() + 0.5, cols[cc].mean() + 0.5   # centre of the dot
        assert abs(peak_row - row) <= 1.0 and abs(peak_col - col) <= 1.0, (name, peak_row - row, peak_col - col)


def test_milky_way_emerges_from_the_catalogue():
    """The galactic plane crosses the ecliptic near longitudes 90 and 270: denser there."""
    from PIL import Image
    sky = np.asarray(Image.open(ROOT / "textures" / "stars.png").convert("L"), dtype=np.float64)
    h, w = sky.shape
    band = sky[int(0.45 * h):int(0.55 * h)]
    near_gc = band[:, int(266 / 360 * w) - 40:int(266 / 360 * w) + 40].mean()
    away = band[:, int(175 / 360 * w) - 40:int(175 / 360 * w) + 40].mean()
    assert near_gc > 2 * away


def test_regeneration_is_deterministic():
    import make_textures
    for name in ("moon", "jupiter", "stars", "earth"):
        a, fmt = make_textures.make(name, 256)
        b, _ = make_textures.make(name, 256)
        assert a == b, name


@pytest.mark.bpy
def test_missing_texture_falls_back_to_flat_colour_with_a_warning():
    from gluniverse_addon.scene import materials
    with pytest.warns(UserWarning, match="not found"):
        assert materials.load_image("no_such_map.jpg", "Vulcan") is None
