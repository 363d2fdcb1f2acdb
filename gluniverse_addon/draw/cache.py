"""The draw routine's one cache: every GPU object (batches, vertex formats, uniform buffers, textures, shaders,
the viewport's offscreen) and every memo gluniverse_addon/draw keeps between draws lives in CACHE, and
CACHE.clear() empties all of it at once.

clear() runs on unregister, after a file load (load_post), after an undo or redo step, at interpreter exit
(atexit: the GPU objects are freed while Blender and its GPU context still exist, before Blender's own exit
runs) and in tests.  Every module of draw/ reads its tables through CACHE's attributes each time (never a
reference kept across calls), so clear() rebinding fresh tables cannot leave a module holding an old one.
Each table has its own key and size limit, written where it is filled.
"""
from __future__ import annotations

import atexit
import functools

from ..core.orbits import PathCache


class DrawCache:
    """The tables below, by the module that fills them."""

    def __init__(self):
        self.viewport_frame = {}
        self.clear()

    def clear(self):
        """Forget everything: GPU objects are released (the viewport's offscreen freed now, the rest when
        Python drops them), memos are made again at the next draw."""
        offscreen = self.viewport_frame.get("offscreen")
        if offscreen is not None:
            offscreen.free()
        self.shaders = {}             # (make function, its arguments) -> GPUShader (gpu_cached)
        # batches.py
        self.batches = {}             # (id(shader), mesh session_uid) -> GPUBatch
        self.textures = {}            # flat colour rounded to 6 digits -> 1 x 1 GPUTexture
        self.flat = {}                # flat colour as stored -> its texture in textures
        self.term_batches = {}        # (id(shader), key) -> GPUBatch of generated geometry
        self.bounds = {}              # mesh session_uid -> bounding radius of its batch
        self.last_bound = None        # the bound of the mesh body_batch() was last asked for
        self.dirty = set()            # session_uid of meshes whose geometry changed
        self.formats = {}             # ((attribute, width), ...) -> GPUVertFormat
        # frame_state.py
        self.snapshots = {}           # (build_id, frame) -> Snapshot
        self.exact_positions = {}     # (build_id, frame) -> {body: world position}
        # shadow_state.py
        self.shadow_blocks = {}       # (build_id, frame) -> {body: GluShadows block}
        self.sphere_radii = {}        # body -> radius of its shadow sphere (km)
        # scene_draw.py
        self.ubos = None              # scene_draw._Ubos, made at the first draw
        self.light = {}               # light settings -> the light block's bytes after the position
        self.planes = {}              # projection bytes -> its frustum planes
        # terms.py
        self.term_textures = {}       # "ring_table" | "atm_lut" -> GPUTexture
        self.atmosphere_params = {}   # true radius (km) -> the Earth's medium
        self.term_memo = {}           # "rings" | "limb" | "glare" -> (key, value) of the last call
        self.atmosphere_heads = {}    # (radius, top, samples, scale) -> the block's bytes before the eye
        # overlays.py
        self.body_colours = {}        # body -> its overlay colour (read-only array)
        self.path_frames = {}         # (build, scale, focus, span, body, frame) -> (age, points)
        self.orbit_paths = PathCache()
        self.label_widths = {}        # (font id, font px, text) -> width px
        self.overlay_geometry = {}    # everything the lines and labels are made of -> (projected, batch, layout)
        self.marker_heads = {}        # (projection bytes, size) -> the marker block's head bytes
        self.marker_colours = {}      # body names -> the marker block's colour bytes
        self.marker_ubos = []         # [GPUUniformBuf, the bytes it holds] per chunk of MARKER_SLOTS bodies
        self.marker_batches = {}      # id(shader) -> GPUBatch of the marker quads
        # sky.py
        self.sky = {}                 # "catalogue" | "fixed stars" | "cones" | "warned" | ("moving stars", year) |
        #                               ("star batch", year, limit) | ("background",) | ("sphere", id) | "ubo"
        self.sky_rotations = {}       # Stars world matrix -> its rotation
        self.sky_views = {}           # view rotation, projection, size and settings -> (batch, ranges, block)
        self.sky_products = {}        # view bytes -> (sky rotation, view rotation @ sky rotation)
        # mesh_bounds.py
        self.inner_radii = {}         # (mesh session_uid, counts, radii) -> (inner radius, outer radius)
        # viewport.py
        self.viewport_frame = {}      # "offscreen" -> GPUOffScreen, "batch" -> the blit triangle
        self.viewport_notices = {}    # area pointer -> the header text set on it


CACHE = DrawCache()
atexit.register(CACHE.clear)


def gpu_cached(make):
    """A decorator: make(*args) once per set of arguments, kept in CACHE.shaders (the shaders)."""
    @functools.wraps(make)
    def get(*args):
        key = (make, args)
        hit = CACHE.shaders.get(key)
        if hit is None:
            hit = CACHE.shaders[key] = make(*args)
        return hit
    return get
