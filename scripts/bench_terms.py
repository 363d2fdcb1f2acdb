"""Throughput of the lighting terms on the GPU evaluator and the atmosphere's samples against error.

    .venv/bin/python scripts/bench_terms.py [--samples 1000000]

Prints a Markdown table: per term, samples/s of the GLSL (glsl_reference.gpu.terms; upload, draw and read
back included) and of its float64 NumPy reference; then the 16-ray limb/disc set's worst error of
the shader's march against the fine quadrature, as a fraction of the brightest value, per sample count.
"""
import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))


def best_rate(fn, n, repeats=3):
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return n / min(times)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=1_000_000)
    n = ap.parse_args().samples
    import bpy  # noqa: F401  (gpu needs it)
    from glsl_reference import atmosphere as ref_atm
    from glsl_reference import limb as ref_limb
    from glsl_reference import rings as ref_rings
    from glsl_reference.gpu import terms as g
    from gluniverse_addon.core import atmosphere, limb, rings
    from test_atmosphere import SUN, limb_rays

    rng = np.random.default_rng(0)
    a, c, r_in, r_out = rings.radii_km()
    pole = np.array([0.0, 0.0, 1.0])
    centre = np.array([2e5, -3e5, 1e5])
    rg = dict(centre=centre, pole=pole, a=a, c=c, r_in=r_in, r_out=r_out, sun_radius=4.9e-4)
    block = rings.pack(centre, pole, a, c, r_in, r_out, 4.9e-4)
    table = rings.profile()
    r, ph = rng.uniform(r_in, r_out, n), rng.uniform(0, 2 * np.pi, n)
    P = centre + np.stack([r * np.cos(ph), r * np.sin(ph), np.zeros(n)], axis=1)
    V = rng.normal(size=(n, 3))
    V /= np.linalg.norm(V, axis=1, keepdims=True)
    L = rng.normal(size=(n, 3))
    L /= np.linalg.norm(L, axis=1, keepdims=True)
    mu = rng.uniform(0, 1, n)
    lblock = limb.pack(4.65e-3, 0.05)
    R = atmosphere.EARTH["radius"]
    o = rng.normal(size=(n, 3))
    o = o / np.linalg.norm(o, axis=1, keepdims=True) * 3 * R
    d = rng.normal(size=(n, 3)) * R - o
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    lut = atmosphere.transmittance_lut(atmosphere.EARTH)
    m = min(n, 20_000)                                   # the references are slower
    rows = [
        ("ring shade (glu_ring_shade)", lambda: g.ring_shade(P, V, L, block, table),
         lambda: ref_rings.shade(P[:m], V[:m], L[:m], rg, table)),
        ("ring shadow on Saturn", lambda: g.ring_shadow_on_planet(P, L, block, table),
         lambda: ref_rings.ring_shadow(P[:m], L[:m], rg, table)),
        ("Saturn's shadow on the rings", lambda: g.planet_shadow_on_ring(P, L, block, table),
         lambda: ref_rings.planet_shadow(P[:m], L[:m], rg)),
        ("limb darkening", lambda: g.limb(mu, lblock), lambda: ref_limb.factor(mu[:m], limb.COEFFICIENTS)),
    ]
    for samples in (8, 16, 32):
        ab = atmosphere.pack(atmosphere.EARTH, samples)
        rows.append((f"atmosphere, {samples} samples", lambda ab=ab: g.atmosphere(o, d, SUN, ab, lut),
                     lambda s=samples: ref_atm.march(o[:2000], d[:2000], SUN, atmosphere.EARTH, s, lut)))
    g.limb(mu[:10], lblock)                              # GPU context and shaders outside the timing
    print("| term | GPU samples/s | float64 reference samples/s |")
    print("|---|---|---|")
    for name, gpu_fn, ref_fn in rows:
        gpu_rate = best_rate(gpu_fn, n)
        k = 2000 if name.startswith("atmosphere") else m
        print(f"| {name} | {gpu_rate:,.0f} | {best_rate(ref_fn, k, 1):,.0f} |")
    t = time.perf_counter()
    lut = atmosphere.transmittance_lut(atmosphere.EARTH)
    print(f"\noptical-depth table {lut.shape[1]} x {lut.shape[0]} built in {time.perf_counter() - t:.2f} s")
    o2, d2 = limb_rays([0.0, 3.0, 8.0, 15.0, 25.0, 40.0], [0.0, 45.0, 80.0, 88.0, 92.0])
    exact = ref_atm.exact(o2, d2, SUN, atmosphere.EARTH, steps=4000)
    print("\n" + draw_costs())
    print("\n| atmosphere samples | worst error / brightest value (30 limb rays) |")
    print("|---|---|")
    for samples in (4, 8, 16, 32, 64):
        err = np.max(np.abs(ref_atm.march(o2, d2, SUN, atmosphere.EARTH, samples, lut) - exact)) / np.max(exact)
        print(f"| {samples} | {err:.4f} |")


def draw_costs(width=1280, height=720):
    """Milliseconds for one term draw into a width x height RGBA32F offscreen (read back, the batch
    and the table texture upload included), against the same offscreen cleared and read back with
    nothing drawn."""
    import gpu
    from test_terms_gpu import _gl_atmosphere, _gl_rings, _look_at, _perspective

    from gluniverse_addon.core import atmosphere, ephemeris, rings, timescale

    def empty():
        off = gpu.types.GPUOffScreen(width, height, format="RGBA32F")
        with off.bind():
            fb = gpu.state.active_framebuffer_get()
            fb.clear(color=(0.0, 0.0, 0.0, 0.0))
            fb.read_color(0, 0, width, height, 4, 0, "FLOAT")
        off.free()

    jd = timescale.utc_to_tdb(timescale.parse_utc("2017-10-16T00:00:00Z"))
    n = rings.pole(jd)
    sun = -ephemeris.position("Saturn", jd).reshape(3)
    sun /= np.linalg.norm(sun)
    a, c, r_in, r_out = rings.radii_km()
    rg = dict(centre=np.zeros(3), pole=n, a=a, c=c, r_in=r_in, r_out=r_out, sun_radius=4.9e-4)
    eye = 400_000.0 * (0.94 * np.cross(n, sun) / np.linalg.norm(np.cross(n, sun)) + 0.34 * n)
    view, proj = _look_at(eye, np.zeros(3), n), _perspective(45, width / height, 1e3, 2e6)
    table = rings.profile()
    R = atmosphere.EARTH["radius"]
    e_view = _look_at(np.array([0.0, -3.0 * R, 0.0]), np.zeros(3), np.array([0.0, 0.0, 1.0]))
    e_proj = _perspective(45, width / height, 10.0, 1e6)
    lut = atmosphere.transmittance_lut(atmosphere.EARTH)
    rows = [("nothing drawn (clear and read back)", empty),
            ("rings (annulus about 40 % of the frame)", lambda: _gl_rings(width, height, view, proj, rg, sun, table))]
    for samples in (8, 16, 32):
        rows.append((f"atmosphere shell, {samples} samples (the Earth about 45 % of the frame)",
                     lambda s=samples: _gl_atmosphere(width, height, e_view, e_proj, np.zeros(3), np.array([1.0, 0, 0]),
                                                      atmosphere.EARTH, s, 1.0, lut)))
    lines = [f"| draw, {width} x {height} | ms (best of 3) |", "|---|---|"]
    for name, fn in rows:
        fn()
        times = []
        for _ in range(3):
            t = time.perf_counter()
            fn()
            times.append(time.perf_counter() - t)
        lines.append(f"| {name} | {1000 * min(times):.0f} |")
    return "\n".join(lines)


if __name__ == "__main__":
    main()
