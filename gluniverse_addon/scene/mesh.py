"""UV-sphere meshes from core.sphere arrays (seam duplicated, exact normals), written in bulk."""
import bpy
import numpy as np

from ..core import sphere


def uv_sphere_mesh(name, segments, rings, radius_eq=1.0, radius_polar=1.0, *, inside=False):
    """A new mesh datablock; inside=True flips the faces (a sky sphere seen from within)."""
    pos, nrm, uvs, tris = sphere.uv_sphere(segments, rings, radius_eq, radius_polar)
    if inside:
        tris = tris[:, ::-1]
        nrm = -nrm
    me = bpy.data.meshes.new(name)
    me.vertices.add(len(pos))
    me.vertices.foreach_set("co", pos.astype(np.float32).ravel())
    corners = tris.ravel().astype(np.int32)
    me.loops.add(len(corners))
    me.loops.foreach_set("vertex_index", corners)
    me.polygons.add(len(tris))
    me.polygons.foreach_set("loop_start", np.arange(0, len(corners), 3, dtype=np.int32))
    me.polygons.foreach_set("loop_total", np.full(len(tris), 3, dtype=np.int32))
    me.polygons.foreach_set("use_smooth", np.ones(len(tris), dtype=bool))
    uv_layer = me.uv_layers.new(name="UVMap")
    uv_layer.data.foreach_set("uv", uvs[corners].astype(np.float32).ravel())
    me.update(calc_edges=True)
    me.validate(clean_customdata=False)
    me.normals_split_custom_set_from_vertices(nrm.tolist())
    return me


def mesh_arrays(me):
    """(positions, normals, uvs) per triangle corner, float32, for GPU batches."""
    me.calc_loop_triangles()
    n_tri = len(me.loop_triangles)
    loops = np.empty(n_tri * 3, dtype=np.int32)
    me.loop_triangles.foreach_get("loops", loops)
    verts = np.empty(len(me.loops), dtype=np.int32)
    me.loops.foreach_get("vertex_index", verts)
    co = np.empty(len(me.vertices) * 3, dtype=np.float32)
    me.vertices.foreach_get("co", co)
    normals = np.empty(len(me.loops) * 3, dtype=np.float32)
    me.corner_normals.foreach_get("vector", normals) if hasattr(me, "corner_normals") else \
        me.loops.foreach_get("normal", normals)
    uv = np.zeros(len(me.loops) * 2, dtype=np.float32)
    if me.uv_layers.active:
        me.uv_layers.active.data.foreach_get("uv", uv)
    co = co.reshape(-1, 3)[verts[loops]]
    return co, normals.reshape(-1, 3)[loops], uv.reshape(-1, 2)[loops]
