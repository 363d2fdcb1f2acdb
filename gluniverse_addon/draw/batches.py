"""GPU batches and textures, built once per mesh / image and reused across frames.

Batches are keyed by the mesh's session_uid (never reused within a session; a freed mesh's memory
address can be) and the mesh's vertex and corner counts.  Geometry edits mark a mesh dirty through
a depsgraph handler (mark_dirty), so a draw never hashes vertices; batches of meshes that no longer
exist are dropped whenever a new batch is made, so the cache holds at most the live meshes.
"""
from __future__ import annotations

import numpy as np

_batches = {}
_textures = {}
_flat = {}                 # flat colour as stored -> its texture in _textures (rounded to 6 digits)
_terms = {}
_bounds = {}               # mesh session_uid -> ((vertices, corners), bounding radius) of its last batch
_dirty = set()


def invalidate():
    _batches.clear()
    _bounds.clear()
    _textures.clear()
    _flat.clear()
    _dirty.clear()


def mark_dirty(mesh_uid):
    """The geometry of the mesh with this session_uid changed: rebuild its batches at the next draw."""
    _dirty.add(mesh_uid)


def cache_size():
    return len(_batches)


def _evict_dead():
    import bpy
    live = {me.session_uid for me in bpy.data.meshes}
    for key in [k for k in _batches if k[1] not in live]:
        del _batches[key]
    for uid in [u for u in _bounds if u not in live]:
        del _bounds[uid]


def body_batch(shader, me):
    """The mesh's batch for `shader`, rebuilt only when the geometry changed."""
    uid = me.session_uid
    key = (id(shader), uid)
    shape = (len(me.vertices), len(me.loops))
    if uid in _dirty:
        for stale in [k for k in _batches if k[1] == uid]:
            del _batches[stale]
        _bounds.pop(uid, None)
        _dirty.discard(uid)
    cached = _batches.get(key)
    if cached is None or cached[0] != shape:
        from ..scene.mesh import mesh_arrays
        if cached is None:
            _evict_dead()
        co, nor, uv = mesh_arrays(me)
        # The compiler drops unused inputs.  Blender 4.2's attrs_info_get() still lists them, typed None, and
        # repeats a live one (the unlit shader: pos, uv None, pos): batch_for_shader, which builds its format
        # from that list, gave the batch a second 'pos' it never filled, and the draw read that one (the
        # geocentric Sun's core as white triangles from stale memory).  So the format is made here.
        wanted = {name for name, kind in shader.attrs_info_get() if kind is not None}
        data = {k: v for k, v in {"pos": co, "nor": nor, "uv": uv}.items() if k in wanted}
        cached = _batches[key] = (shape, triangles(data))
        _bounds[uid] = (shape, float(np.sqrt(np.max(np.einsum("ij,ij->i", co, co)))) if len(co) else 0.0)
    return cached[1]


def last_bound(me):
    """The bounding radius body_batch() recorded for the mesh's batch: call it right after body_batch(me),
    which has just checked the batch against the mesh (None if it has none)."""
    hit = _bounds.get(me.session_uid)
    return None if hit is None else hit[1]


def bound_radius(me):
    """The largest distance of a vertex of the mesh from its origin, as its current batch was built from
    (None before the first batch, after a geometry edit, or when the vertex or corner count changed)."""
    uid = me.session_uid
    hit = _bounds.get(uid)
    if hit is None or uid in _dirty or hit[0] != (len(me.vertices), len(me.loops)):
        return None
    return hit[1]


def term_batch(shader, key, make):
    """A batch of generated geometry (the rings' annulus, the atmosphere shell) for `shader`, made once
    per key from make() -> {attribute: array}."""
    full = (id(shader), key)
    batch = _terms.get(full)
    if batch is None:
        from gpu_extras.batch import batch_for_shader
        batch = _terms[full] = batch_for_shader(shader, "TRIS", make())
    return batch


_formats = {}


def vertex_buffer(content):
    """A vertex buffer of float32 attributes {name: (n, k) array}, its format made once per set of attributes
    (batch_for_shader's work less its shader introspection)."""
    import gpu
    layout = tuple((name, int(data.shape[1])) for name, data in content.items())
    fmt = _formats.get(layout)
    if fmt is None:
        fmt = _formats[layout] = gpu.types.GPUVertFormat()
        for name, width in layout:
            fmt.attr_add(id=name, comp_type="F32", len=width, fetch_mode="FLOAT")
    vbo = gpu.types.GPUVertBuf(fmt, len(next(iter(content.values()))))
    for name, data in content.items():
        vbo.attr_fill(name, data)
    return vbo


def triangles(content):
    """A TRIS batch of vertex_buffer(content), for geometry made anew every frame (the Sun's glare quad, the
    overlays' markers and lines) and the bodies' meshes: a tenth of batch_for_shader's cost."""
    import gpu
    return gpu.types.GPUBatch(type="TRIS", buf=vertex_buffer(content))


def draw_with(shader, batch, blocks, samplers):
    """Bind `shader` with its uniform blocks [(name, GPUUniformBuf)] and samplers [(name, GPUTexture)] and draw
    `batch` (the bodies' and the terms' draws: their blocks are made before any draw of the frame)."""
    shader.bind()
    for name, ubo in blocks:
        shader.uniform_block(name, ubo)
    for name, tex in samplers:
        shader.uniform_sampler(name, tex)
    batch.draw(shader)


def draw_all(plans):
    """draw_with() for each (shader, batch, blocks, samplers) in order, binding a shader, block or sampler
    only where it differs from what the draw before it left bound.  Buffer and texture bindings belong to
    the GPU context, not to a shader, so they hold from one draw to the next; their slots are the
    shader's, so another shader binds everything again.  The bodies share the light, the empty shadow and
    ring blocks and the ring table: a third of the calls."""
    current, bound = None, {}
    for shader, batch, blocks, samplers in plans:
        if shader is not current:
            shader.bind()
            current, bound = shader, {}
        for name, ubo in blocks:
            if bound.get(name) is not ubo:
                shader.uniform_block(name, ubo)
                bound[name] = ubo
        for name, tex in samplers:
            if bound.get(name) is not tex:
                shader.uniform_sampler(name, tex)
                bound[name] = tex
        batch.draw(shader)


def albedo_texture(ob, g=None):
    """The object's texture image, or a 1 x 1 texture of its flat colour (g: ob.gl_universe, if at hand)."""
    if g is None:
        g = ob.gl_universe
    image = g.image
    if image is not None:
        import gpu
        return gpu.texture.from_image(image)
    raw = tuple(g.flat_color[:])
    tex = _flat.get(raw)
    if tex is None:
        import gpu
        colour = tuple(round(float(c), 6) for c in raw)
        tex = _textures.get(colour)
        if tex is None:
            data = np.array([*colour, 1.0], dtype=np.float32)
            buf = gpu.types.Buffer("FLOAT", 4, data)
            tex = _textures[colour] = gpu.types.GPUTexture((1, 1), format="RGBA32F", data=buf)
        _flat[raw] = tex
    return tex


def on_depsgraph_update(scene, depsgraph):
    """depsgraph_update_post handler: meshes whose geometry changed get new batches."""
    import bpy
    for update in depsgraph.updates:
        if update.is_updated_geometry:
            idblock = update.id.original
            if isinstance(idblock, bpy.types.Object) and idblock.type == "MESH":
                idblock = idblock.data
            if isinstance(idblock, bpy.types.Mesh):
                mark_dirty(idblock.session_uid)
