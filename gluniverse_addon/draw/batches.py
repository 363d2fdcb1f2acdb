"""GPU batches and textures, built once per mesh / image and reused across frames.

Batches are keyed by the mesh's session_uid (never reused within a session; a freed mesh's memory
address can be).  Geometry edits mark a mesh dirty through a depsgraph handler (mark_dirty), as they
reach Blender's own evaluated meshes, so a draw reads nothing of the mesh but its id; batches of meshes
that no longer exist are dropped whenever a new batch is made, so the cache holds at most the live meshes.
"""
from __future__ import annotations

import numpy as np

from .cache import CACHE


def mark_dirty(mesh_uid):
    """The geometry of the mesh with this session_uid changed: rebuild its batches at the next draw."""
    CACHE.dirty.add(mesh_uid)


def cache_size():
    return len(CACHE.batches)


def _evict_dead():
    import bpy
    live = {me.session_uid for me in bpy.data.meshes}
    for key in [k for k in CACHE.batches if k[1] not in live]:
        del CACHE.batches[key]
    for uid in [u for u in CACHE.bounds if u not in live]:
        del CACHE.bounds[uid]


def body_batch(shader, me):
    """The mesh's batch for `shader`, rebuilt only after a geometry edit (mark_dirty)."""
    uid = me.session_uid
    key = (id(shader), uid)
    if uid in CACHE.dirty:
        for stale in [k for k in CACHE.batches if k[1] == uid]:
            del CACHE.batches[stale]
        CACHE.bounds.pop(uid, None)
        CACHE.dirty.discard(uid)
    batch = CACHE.batches.get(key)
    if batch is None:
        from ..scene.mesh import mesh_arrays
        _evict_dead()
        co, nor, uv = mesh_arrays(me)
        # The compiler drops unused inputs.  Blender 4.2's attrs_info_get() still lists them, typed None, and
        # repeats a live one (the unlit shader: pos, uv None, pos): batch_for_shader, which builds its format
        # from that list, gave the batch a second 'pos' it never filled, and the draw read that one (the
        # geocentric Sun's core as white triangles from stale memory).  So the format is made here.
        wanted = {name for name, kind in shader.attrs_info_get() if kind is not None}
        data = {k: v for k, v in {"pos": co, "nor": nor, "uv": uv}.items() if k in wanted}
        batch = CACHE.batches[key] = triangles(data)
        CACHE.bounds[uid] = float(np.sqrt(np.max(np.einsum("ij,ij->i", co, co)))) if len(co) else 0.0
    CACHE.last_bound = CACHE.bounds.get(uid)
    return batch


def last_bound():
    """The bounding radius (the largest distance of a vertex from the origin) of the mesh body_batch() was
    last asked for, as its batch was built: call it right after body_batch()."""
    return CACHE.last_bound


def term_batch(shader, key, make):
    """A batch of generated geometry (the rings' annulus, the atmosphere shell) for `shader`, made once
    per key from make() -> {attribute: array}."""
    full = (id(shader), key)
    batch = CACHE.term_batches.get(full)
    if batch is None:
        from gpu_extras.batch import batch_for_shader
        batch = CACHE.term_batches[full] = batch_for_shader(shader, "TRIS", make())
    return batch



def vertex_buffer(content):
    """A vertex buffer of float32 attributes {name: (n, k) array}, its format made once per set of attributes
    (batch_for_shader's work less its shader introspection)."""
    import gpu
    layout = tuple((name, int(data.shape[1])) for name, data in content.items())
    fmt = CACHE.formats.get(layout)
    if fmt is None:
        fmt = CACHE.formats[layout] = gpu.types.GPUVertFormat()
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
    tex = CACHE.flat.get(raw)
    if tex is None:
        import gpu
        colour = tuple(round(float(c), 6) for c in raw)
        tex = CACHE.textures.get(colour)
        if tex is None:
            data = np.array([*colour, 1.0], dtype=np.float32)
            buf = gpu.types.Buffer("FLOAT", 4, data)
            tex = CACHE.textures[colour] = gpu.types.GPUTexture((1, 1), format="RGBA32F", data=buf)
        CACHE.flat[raw] = tex
    return tex


def on_undo(*_args):
    """undo_post / redo_post handler: an undo step re-reads the meshes it changed (keeping their session_uid), so
    every mesh batch is made again at the next draw (with everything else the draw cache holds)."""
    CACHE.clear()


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
