"""Orbit paths as curve objects, so EEVEE and Cycles frames can show them too (when asked).

Each curve is a poly spline of core.orbits.path at the epoch date, in the frame of the body's
parent: planets relative to the Sun (parented to the Sun's System empty, which moves in a
true-scale scene about another focus), the Moon relative to the Earth (parented to the Earth's
System empty).  A bevelled tube with an emission-only material in the body's colour.
"""
from __future__ import annotations

import bpy
import numpy as np

from ..core import bodies, orbits

CURVE_PX = 0.75        # tube radius in pixels of the default camera


def _system(b, name):
    """The body's System empty: made by this build, else the scene's owned one (or None)."""
    for idb in b.made:
        if isinstance(idb, bpy.types.Object) and idb.gl_universe.role == "SYSTEM" and idb.gl_universe.body == name:
            return idb
    from .ownership import anchor
    return anchor(b.scene, name)


def _material(b, name, colour):
    mat = b.own(bpy.data.materials.new(f"GL-Universe {name} orbit"))
    mat.use_nodes = True
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    nodes.clear()
    out = nodes.new("ShaderNodeOutputMaterial")
    emit = nodes.new("ShaderNodeEmission")
    emit.inputs["Color"].default_value = (*colour, 1.0)
    emit.inputs["Strength"].default_value = 1.0
    links.new(emit.outputs[0], out.inputs["Surface"])
    return mat


def local_path(name, jd_tdb, mode, focus):
    """Points (n, 3) of `name`'s orbit relative to its parent's place at jd_tdb, and the parent."""
    _, pts = orbits.path(name, jd_tdb, mode=mode, focus=focus)
    parent = "Earth" if name == "Moon" else "Sun"
    if parent == "Earth":
        _, anchor = orbits.path("Earth", jd_tdb, mode=mode, focus=focus, samples=16)
    elif mode == "true" and focus != "Sun":
        _, anchor = orbits.path("Sun", jd_tdb, mode=mode, focus=focus, samples=16)
    else:
        anchor = np.zeros((1, 3))
    return pts - anchor[0], parent


def add_orbit_curves(b, names=None, *, radius=None):
    """Curve objects for the orbits of `names` (default: every body with one) at the build's
    epoch, owned by the build.  radius: tube radius in scene units (default CURVE_PX pixels of the
    default camera, from the key budget).  Returns {name: curve object}."""
    o = b.o
    if o.get("preset", "solar_system") != "solar_system" or o["scale"] not in ("compressed", "true"):
        raise ValueError("scene: orbit curves need a solar_system build in compressed or true scale")
    if radius is None:                       # the build's own budget: the scene's state is set after it
        radius = CURVE_PX * o["key_budget"] / o["tolerance_px"]
    if not (np.isfinite(radius) and radius > 0):
        raise ValueError(f"radius: must be > 0, got {radius!r}")
    focus = o.get("focus", "Sun")
    wanted = names or [n for n in bodies.BODY_NAMES if n != "Sun"]
    out = {}
    for name in wanted:
        name = bodies.canonical(name)
        pts, parent = local_path(name, o["jd_tdb"], o["scale"], focus)
        if not len(pts):
            continue
        curve = b.own(bpy.data.curves.new(f"{name} Orbit", "CURVE"))
        curve.dimensions = "3D"
        curve.bevel_depth = float(radius)
        curve.bevel_resolution = 2
        spline = curve.splines.new("POLY")
        spline.points.add(len(pts) - 1)
        co = np.concatenate([pts, np.ones((len(pts), 1))], axis=1).astype(np.float32)
        spline.points.foreach_set("co", co.ravel())
        colour = tuple(float(c) for c in bodies.get(name).flat_color)
        curve.materials.append(_material(b, name, colour))
        ob = b.obj(f"{name} Orbit", curve, _system(b, parent), role="OTHER", body=name)
        out[name] = ob
    return out
