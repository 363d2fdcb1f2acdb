"""The sky in GL_UNIVERSE frames and the viewport: catalogue stars as GPU points at infinity over
a low-resolution diffuse map of the unresolved faint sky (rotation only, like the sky sphere).

Photometry: a star of V magnitude m carries the energy  E = brightness * K * 10^(-0.4 m)  spread
by a two-Gaussian point-spread function (core sigma 0.6 px, 4 % of the light in a 4 px halo),
so the frame's summed light of each star is proportional to its flux.  K puts the core peak of
a V = 2 star at 1.0 (linear) at brightness 1: stars brighter than that saturate and look larger,
a V = 8 star peaks at 0.004 (13 sRGB levels).  Colour: B-V -> temperature (Ballesteros 2012) ->
blackbody RGB at luminance 1 (starfield.blackbody_rgb).
"""
from __future__ import annotations

import math
import warnings

import numpy as np

from ..core import starfield
from ..core.constants import J2000
from . import frame_state
from .cache import CACHE
from .matrices import ops as M
from .matrices import raw_bytes

CORE_SIGMA_PX = 0.6          # FWHM 1.4 px: the minimum footprint, still sampled without aliasing
HALO_SIGMA_PX = 4.0
HALO_FRACTION = 0.04
SATURATION_MAG = 2.0         # core peak 1.0 at brightness 1
FOOTPRINT_THRESHOLD = 2e-4   # linear; the quad ends where the PSF falls below this
MAX_RADIUS_PX = 48.0
# The catalogue stops at G = 10, so most of the Milky Way's real surface brightness (fainter stars)
# is missing; the faint stars it holds trace where that light is, with less contrast than the
# unresolved light has (the fainter the stars, the more they crowd to the galactic plane).  So the
# map is normalised to its 99th percentile, squared, and put at 0.015 linear (about 32 sRGB levels)
# at brightness 1: the Milky Way is there, the galactic poles stay dark.
BACKGROUND_LEVEL = 0.015
BACKGROUND_PERCENTILE = 99.0
BACKGROUND_CONTRAST = 2.0
BACKGROUND_BV = 0.8          # integrated old-disc starlight is yellowish

def settings(scene):
    """(star_brightness, limiting_magnitude) from scene.gl_universe, checked."""
    g = getattr(scene, "gl_universe", None)
    brightness = float(getattr(g, "star_brightness", 1.0))
    limit = float(getattr(g, "limiting_magnitude", starfield.DEFAULT_LIMITING_MAG))
    if not (math.isfinite(brightness) and brightness > 0):
        raise ValueError(f"star_brightness: must be > 0, got {brightness!r}")
    if not (math.isfinite(limit) and limit >= -2.0):
        raise ValueError(f"limiting_magnitude: must be >= -2, got {limit!r}")
    return brightness, min(limit, starfield.MAX_POINT_MAG)


def energy_scale(brightness):
    """K * brightness: the energy of a V = 0 star (summed linear luminance over its pixels)."""
    return brightness * 2 * math.pi * CORE_SIGMA_PX ** 2 / ((1 - HALO_FRACTION) * 10 ** (-0.4 * SATURATION_MAG))


def _epoch(scene, frame=None):
    try:
        from ..scene import frame_to_jd
        return frame_to_jd(scene, scene.frame_current + scene.frame_subframe if frame is None else frame)
    except (ValueError, KeyError, AttributeError):
        return J2000


_NOT_GIVEN = object()


def _sky_rotation(scene, ob=_NOT_GIVEN, world=None):
    """The Stars object's world rotation (the textured sphere's frame), identity without one (the
    polar factor of its 3x3, remembered for the same matrix: the sky object does not move).
    ob: the scene's Stars object (or None) when the caller has it; world: its world matrix (draw.matrices
    backend, as draw_scene evaluated it), which is then not read again."""
    if world is not None:
        key = raw_bytes(world)
        hit = CACHE.sky_rotations.get(key)
        if hit is None:
            hit = _remember_rotation(key, np.array([M.column(world, i) for i in range(3)], dtype=np.float64).T)
        return hit
    if ob is _NOT_GIVEN:
        from ..scene import body_objects
        ob = body_objects(scene).get("Stars")
    if ob is None:
        return np.eye(3)
    rows = tuple(tuple(r[:3]) for r in ob.matrix_world[:3])
    hit = CACHE.sky_rotations.get(rows)
    if hit is None:
        hit = _remember_rotation(rows, np.array(rows, dtype=np.float64))
    return hit


def _remember_rotation(key, m3):
    if len(CACHE.sky_rotations) > 8:
        CACHE.sky_rotations.clear()
    u, _, vt = np.linalg.svd(m3)
    hit = CACHE.sky_rotations[key] = u @ vt
    return hit


TILE_CELLS = 8               # cube-map cells per face edge: 384 sky tiles of about 11 degrees
CULL_TILES = True            # draw only the tiles that can reach the frame (False: all, for checks)


def _tile_index(u):
    """Cube-map tile (0 .. 6 TILE_CELLS^2 - 1) of unit directions (n, 3)."""
    a = np.abs(u)
    k = np.argmax(a, axis=1)
    rows = np.arange(len(u))
    major = u[rows, k]
    face = 2 * k + (major < 0)
    s = np.clip((u[rows, (k + 1) % 3] / a[rows, k] + 1.0) * 0.5 * TILE_CELLS, 0, TILE_CELLS - 1).astype(int)
    t = np.clip((u[rows, (k + 2) % 3] / a[rows, k] + 1.0) * 0.5 * TILE_CELLS, 0, TILE_CELLS - 1).astype(int)
    return (face * TILE_CELLS + s) * TILE_CELLS + t


def _tile_cones():
    """(centres (T, 3), angular radii (T,)) of the tiles: the cell centre's direction, and the largest
    angle from it to a corner of the cell (the farthest point of the spherical quadrilateral)."""
    n = TILE_CELLS
    centres, radii = [], []
    for face in range(6):
        k, sign = face // 2, (-1.0 if face % 2 else 1.0)
        for si in range(n):
            for ti in range(n):
                def point(sv, tv):
                    p = np.zeros(3)
                    p[k], p[(k + 1) % 3], p[(k + 2) % 3] = sign, sv, tv
                    return p / np.linalg.norm(p)
                edges = (np.array([si, si + 1]) / n) * 2.0 - 1.0, (np.array([ti, ti + 1]) / n) * 2.0 - 1.0
                c = point(edges[0].mean(), edges[1].mean())
                corners = [point(a, b) for a in edges[0] for b in edges[1]]
                centres.append(c)
                radii.append(max(np.arccos(np.clip(c @ q, -1.0, 1.0)) for q in corners))
    return np.array(centres), np.array(radii)


def _star_quads(u, flux):
    """A vertex buffer of star quads, four vertices a star (star_shader's inputs: dir, corner, flux)."""
    from . import batches
    corners = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]], dtype=np.float32)
    return batches.vertex_buffer({"dir": np.repeat(np.asarray(u, dtype=np.float32), 4, axis=0),
                                  "corner": np.tile(corners, (len(u), 1)),
                                  "flux": np.repeat(np.asarray(flux, dtype=np.float32), 4, axis=0)})


def _directions(data, stars, jd_tdb):
    """starfield.directions of the catalogue stars `stars` (indices) at jd_tdb."""
    return starfield.directions({k: data[k][stars] for k in ("lonlat", "pm")} | {"epoch_jd": data["epoch_jd"]},
                                jd_tdb)


def _catalogue():
    """(the star file's arrays, each star's RGB flux (n, 3), which stars have a proper motion), made once:
    the colours (a blackbody per star, 0.2 s) do not depend on the date."""
    data = starfield.load()
    hit = CACHE.sky.get("catalogue")
    if hit is None or hit[0] is not data:
        rgb = starfield.blackbody_rgb(starfield.bv_temperature(data["bv"].astype(np.float64)))
        flux = rgb * 10 ** (-0.4 * data["vmag"].astype(np.float64))[:, None]
        hit = CACHE.sky["catalogue"] = (data, flux, np.any(data["pm"] != 0, axis=1))
    return hit


def _fixed_stars():
    """(vertex buffer of the stars without a proper motion, in tile order and by V within a tile; each one's
    tile; each one's V), made once: their directions do not depend on the date."""
    data, flux, moving = _catalogue()
    hit = CACHE.sky.get("fixed stars")
    if hit is None or hit[0] is not data:
        fixed = np.nonzero(~moving)[0]
        u = _directions(data, fixed, J2000)
        tiles = _tile_index(u)
        order = np.argsort(tiles, kind="stable")        # the catalogue is sorted by V: kept per tile
        vmag = data["vmag"].astype(np.float64)[fixed][order]
        for k in [k for k in CACHE.sky if k[0] == "star batch"]:
            del CACHE.sky[k]
        hit = CACHE.sky["fixed stars"] = (data, _star_quads(u[order], flux[fixed][order]), tiles[order], vmag)
        if "cones" not in CACHE.sky:
            CACHE.sky["cones"] = _tile_cones()
    return hit[1:]


def _moving_stars(epoch_year):
    """(vertex buffer of the stars with a proper motion, placed at the epoch year; each one's V), made once
    per year (a dozen stars: Barnard's star moves 10 arcsec a year)."""
    data, flux, moving = _catalogue()
    key = ("moving stars", epoch_year)
    hit = CACHE.sky.get(key)
    if hit is None or hit[0] is not data:
        for k in [k for k in CACHE.sky if k[0] == "moving stars"]:
            del CACHE.sky[k]
        idx = np.nonzero(moving)[0]
        vbo = None
        if len(idx):
            u = _directions(data, idx, J2000 + (epoch_year - 2000.0) * 365.25)
            vbo = _star_quads(u, flux[idx])
        hit = CACHE.sky[key] = (data, vbo, data["vmag"].astype(np.float64)[idx])
    return hit[1:]


def _indexed(vbo, keep):
    """A batch of the quads `keep` (star indices into vbo) of a star vertex buffer, or None for none."""
    import gpu
    if vbo is None or not len(keep):
        return None
    idx = keep[:, None].astype(np.int32) * 4 + np.array([0, 1, 2, 0, 2, 3], dtype=np.int32)
    return gpu.types.GPUBatch(type="TRIS", buf=vbo, elem=gpu.types.GPUIndexBuf(type="TRIS", seq=idx.reshape(-1, 3)))


def _star_batch(epoch_year, limit):
    """(batch of the fixed stars at or brighter than `limit` in tile order, or None when there are none;
    where each tile's stars start in it (T + 1,); batch of the moving stars at or brighter than `limit`
    at the epoch year, or None).  An index buffer per limit over the fixed stars' one vertex buffer, so
    the stars of neighbouring tiles are contiguous and a view's tiles take a few draw calls, not one each;
    a new year rebuilds the dozen moving stars only."""
    key = ("star batch", epoch_year, limit)
    hit = CACHE.sky.get(key)
    data = starfield.load()
    if hit is not None and hit[0] is data:                   # the buffers below are made of that file
        return hit[1:]
    fixed, tiles, vmag = _fixed_stars()
    moving, moving_vmag = _moving_stars(epoch_year)
    for k in [k for k in CACHE.sky if k[0] == "star batch"]:
        del CACHE.sky[k]
    keep = np.nonzero(vmag <= limit)[0]
    starts = np.searchsorted(tiles[keep], np.arange(6 * TILE_CELLS ** 2 + 1))
    hit = CACHE.sky[key] = (data, _indexed(fixed, keep), starts,
                         _indexed(moving, np.nonzero(moving_vmag <= limit)[0]))
    return hit[1:]


def star_ranges(starts, rotation, projection, height):
    """[(first star, count)] of a _star_batch to draw: the tiles that can reach the frame (their cone,
    widened by the largest star quad, meets every side plane of the view), neighbours joined into one
    range; every tile for a camera that is not a perspective one."""
    counts = np.diff(starts)
    p = np.asarray(projection, dtype=np.float64)
    visible = counts > 0
    if CULL_TILES and abs(p[3, 3]) < 0.5 and p[1, 1] > 0.0:
        centres, radii = CACHE.sky["cones"]
        cam = centres @ np.asarray(rotation, dtype=np.float64).T
        margin = (MAX_RADIUS_PX + 2.0) * 2.0 / (p[1, 1] * height)      # the largest quad, in radians (an upper bound)
        reach = -np.sin(np.minimum(radii + margin, np.pi / 2))
        for sign, row in ((1, 0), (-1, 0), (1, 1), (-1, 1)):
            n = p[3, :3] + sign * p[row, :3]
            visible &= cam @ (n / np.linalg.norm(n)) >= reach
    tiles = np.nonzero(visible)[0]
    if not len(tiles):
        return []
    first, count = starts[tiles], counts[tiles]
    joins = np.ones(len(tiles), dtype=bool)                # where a range starts: not right after the last
    joins[1:] = first[1:] != first[:-1] + count[:-1]
    at = np.nonzero(joins)[0]
    return list(zip(first[at].tolist(), np.add.reduceat(count, at).tolist()))


def _background_texture():
    import gpu
    key = ("background",)
    if key not in CACHE.sky:
        img = starfield.blur(starfield.diffuse_map(starfield.load()), 4)
        ref = np.percentile(img, BACKGROUND_PERCENTILE)
        tint = starfield.blackbody_rgb(starfield.bv_temperature(BACKGROUND_BV))
        level = ((img / ref) ** BACKGROUND_CONTRAST * BACKGROUND_LEVEL)[::-1]   # row 0 = south for the GPU
        rgba = np.concatenate([level[..., None] * tint, np.zeros(level.shape + (1,))], axis=-1)
        h, w = level.shape
        buf = gpu.types.Buffer("FLOAT", w * h * 4, rgba.astype(np.float32).ravel())
        tex = gpu.types.GPUTexture((w, h), format="RGBA32F", data=buf)
        CACHE.sky[key] = tex
    return CACHE.sky[key]


def _sphere_batch(shader, segments=96, rings=48):
    """A UV sphere of unit directions with map coordinates (u = longitude / 360, v = 0 at the
    south pole), the seam column doubled so u runs 0..1."""
    from gpu_extras.batch import batch_for_shader
    key = ("sphere", id(shader))
    if key not in CACHE.sky:
        u = np.linspace(0.0, 1.0, segments + 1)
        v = np.linspace(0.0, 1.0, rings + 1)
        uu, vv = np.meshgrid(u, v)
        lon, lat = uu * 2 * np.pi, (vv - 0.5) * np.pi
        d = np.stack([np.cos(lat) * np.cos(lon), np.cos(lat) * np.sin(lon), np.sin(lat)], axis=-1)
        i = np.arange((rings + 1) * (segments + 1)).reshape(rings + 1, segments + 1)
        a, b, c, e = i[:-1, :-1], i[:-1, 1:], i[1:, 1:], i[1:, :-1]
        tris = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, e], -1).reshape(-1, 3)])
        CACHE.sky[key] = batch_for_shader(shader, "TRIS", {
            "dir": d.reshape(-1, 3).astype(np.float32), "uv": np.stack([uu, vv], -1).reshape(-1, 2).astype(np.float32)},
            indices=tris.astype(np.int32))
    return CACHE.sky[key]


def _draw_background(ubo):
    """The diffuse map on the sphere at infinity, added to the bound framebuffer (additive)."""
    from .overlay_shaders import sky_background_shader
    bg = sky_background_shader()
    bg.bind()
    bg.uniform_block("sky", ubo)
    bg.uniform_sampler("diffuse_map", _background_texture())
    _sphere_batch(bg).draw(bg)


def _ubo(key, block):
    """The sky's uniform buffer, updated only when `block` is another array than the one it holds."""
    import gpu
    hit = CACHE.sky.get(key)
    if hit is None:
        hit = CACHE.sky[key] = (gpu.types.GPUUniformBuf(block.tobytes()), block)
    elif hit[1] is not block:
        hit[0].update(block.tobytes())
        hit = CACHE.sky[key] = (hit[0], block)
    return hit[0]


solid_angle_weighting = False   # True while draw.panorama draws its cube faces (GluSky.weighting)


def sky_block(rotation, projection, size, brightness, encode_srgb, weighted=False):
    """The GluSky uniform block (float32, column-major) for a world->camera rotation (3x3); weighted: each
    star drawn at the centre pixel's angular size wherever it falls (a panorama's faces, star_vert.glsl)."""
    rot = np.eye(4)
    rot[:3, :3] = rotation
    proj = np.asarray(projection, dtype=np.float64)
    w, h = size
    block = np.concatenate([rot.T.ravel(), proj.T.ravel(),
                            [w, h, 1.0 / w, 1.0 / h],
                            [energy_scale(brightness), CORE_SIGMA_PX, HALO_SIGMA_PX, HALO_FRACTION],
                            [1.0 if encode_srgb else 0.0, FOOTPRINT_THRESHOLD, MAX_RADIUS_PX, brightness],
                            [1.0 if weighted else 0.0, 0.0, 0.0, 0.0]])
    return block.astype(np.float32)


def _view_rotation(view, sky_rotation):
    """view[:3, :3] @ sky_rotation, remembered per view (a NumPy product costs 0.1 ms cold, each frame)."""
    key = view.tobytes()
    hit = CACHE.sky_products.get(key)
    if hit is None or hit[0] is not sky_rotation:
        if len(CACHE.sky_products) > 8:
            CACHE.sky_products.clear()
        hit = CACHE.sky_products[key] = (sky_rotation, view[:3, :3] @ sky_rotation)
    return hit[1]


def _epoch_year(scene, frame):
    """The year the stars' proper motions are applied to, from _epoch's date; in a solar_system frame the
    date of the frame's ephemeris snapshot (the same frame_to_jd value, computed once per window)."""
    jd = None
    if frame is not None and getattr(getattr(scene, "gl_universe", None), "preset", None) == "solar_system":
        try:
            jd = frame_state.heliocentric(scene, frame).jd
        except ValueError:                    # a date beyond the ephemeris: _epoch still gives one
            pass
    if jd is None:
        jd = _epoch(scene, frame)
    return round(2000.0 + (jd - J2000) / 365.25)


def draw_sky(scene, view, projection, size, *, encode_srgb, frame=None, sky_object=_NOT_GIVEN):
    """Draw the diffuse background and the stars into the bound framebuffer.

    view, projection: float64 4x4 (world -> camera, camera -> clip); size: (width, height) px.
    frame: the frame whose date places the stars (proper motion; default the scene's current frame);
    sky_object: the scene's Stars object (or None), when the caller has it at hand (default: looked up).
    Additive blending, no depth test or writes; Blender's GPU state is restored.  Without a
    readable textures/stars.npz it warns once and draws nothing.
    """
    submit = prepare_sky(scene, view, projection, size, encode_srgb=encode_srgb, frame=frame, sky_object=sky_object)
    if submit is not None:
        submit()


def prepare_sky(scene, view, projection, size, *, encode_srgb, frame=None, sky_object=_NOT_GIVEN, sky_world=None):
    """draw_sky's CPU work, done now: returns the call that draws the sky (its uniform buffer is up to date),
    or None when there is nothing to draw.  draw_scene prepares every layer before drawing any, and passes the
    Stars object's evaluated world matrix (sky_world, draw.matrices backend) it has at hand."""
    import gpu
    from .overlay_shaders import star_shader
    w, h = int(size[0]), int(size[1])
    if w < 1 or h < 1:
        raise ValueError(f"size: width and height must be >= 1, got {size!r}")
    brightness, limit = settings(scene)
    try:
        starfield.load()
    except (OSError, ValueError, KeyError) as exc:       # missing or unreadable: warn once, no sky
        if not CACHE.sky.get("warned"):
            CACHE.sky["warned"] = True
            warnings.warn(f"GL-Universe: no star sky ({exc})")
        return None
    view = np.asarray(view, dtype=np.float64)
    rotation = _view_rotation(view, _sky_rotation(scene, sky_object, sky_world))
    epoch_year = _epoch_year(scene, frame)
    stars = star_shader()
    starfield.check_limiting_mag(limit)
    batch, starts, moving = _star_batch(epoch_year, limit)
    # The ranges and the block depend on the rotation, not the eye's place: made once while the view turns not.
    key = (rotation.tobytes(), np.asarray(projection, dtype=np.float64).tobytes(), w, h, limit, brightness,
           bool(encode_srgb), epoch_year, CULL_TILES, solid_angle_weighting)
    hit = CACHE.sky_views.get(key)
    if hit is None or hit[0] is not batch:
        if len(CACHE.sky_views) > 8:
            CACHE.sky_views.clear()
        hit = CACHE.sky_views[key] = (batch, star_ranges(starts, rotation, projection, h) if batch is not None else [],
                             sky_block(rotation, projection, (w, h), brightness, encode_srgb,
                                       solid_angle_weighting))
    _, ranges, block = hit
    ubo = _ubo("ubo", block)

    def submit():
        saved = (gpu.state.depth_test_get(), gpu.state.depth_mask_get(), gpu.state.blend_get())
        try:
            gpu.state.depth_test_set("NONE")
            gpu.state.depth_mask_set(False)
            gpu.state.blend_set("ADDITIVE_PREMULT")
            _draw_background(ubo)
            if ranges or moving is not None:
                stars.bind()
                stars.uniform_block("sky", ubo)
                for first, count in ranges:
                    batch.draw_range(stars, elem_start=6 * first, elem_count=6 * count)
                if moving is not None:                  # a dozen quads: not worth culling
                    moving.draw(stars)
        finally:
            gpu.state.depth_test_set(saved[0])
            gpu.state.depth_mask_set(saved[1])
            gpu.state.blend_set(saved[2])
    return submit
