"""draw_scene()'s CPU cost per call, less the time inside the draw calls."""
from __future__ import annotations

import statistics
import time

import numpy as np

from benchkit import camera, smoking


class _TimedBatch:
    """A batch whose draw() and draw_range() calls are timed (the bodies', the rings' annulus and the atmosphere
    shell's, the overlays' lines and markers, the sky's background sphere and stars): on llvmpipe the driver's
    work runs inside them, on the CPU, where a GPU would do it - the vertex work, and the wait for the queued
    draws before it when a new vertex buffer is drawn; the benchmark reports the routine's CPU cost without it."""
    spent = {"body": 0.0, "term": 0.0, "other": 0.0, "sky": 0.0}
    _wrapped = {}

    def __init__(self, batch, kind):
        self.batch, self.kind = batch, kind

    @classmethod
    def of(cls, batch, kind):
        """One wrapper per batch (the draw routine checks its cached batches by identity)."""
        if batch is None:
            return None
        hit = cls._wrapped.get(id(batch))
        if hit is None or hit[0] is not batch:
            hit = cls._wrapped[id(batch)] = (batch, cls(batch, kind))
        return hit[1]

    def draw(self, shader):
        t0 = time.perf_counter()
        self.batch.draw(shader)
        _TimedBatch.spent[self.kind] += time.perf_counter() - t0

    def draw_range(self, shader, **kwargs):
        t0 = time.perf_counter()
        self.batch.draw_range(shader, **kwargs)
        _TimedBatch.spent[self.kind] += time.perf_counter() - t0

    def __getattr__(self, name):
        return getattr(self.batch, name)


def bench_draw_cpu(rep, quick, plot):
    import gpu
    from gluniverse_addon.draw import batches, overlays, sky
    from gluniverse_addon.scene import build_scene
    from gluniverse_addon.draw.scene_draw import draw_scene
    real = {"body": batches.body_batch, "term": batches.term_batch, "geometry": overlays._overlay_geometry,
            "sphere": sky._sphere_batch, "stars": sky._star_batch, "markers": overlays._marker_batch}
    batches.body_batch = lambda shader, me: _TimedBatch.of(real["body"](shader, me), "body")
    # the rings' annulus and the atmosphere shell: 1k and 16k triangles
    batches.term_batch = lambda shader, key, make: _TimedBatch.of(real["term"](shader, key, make), "term")

    def timed_geometry(*args, **kwargs):         # the overlays' one batch of lines and markers
        projected, batch, layout = real["geometry"](*args, **kwargs)
        return projected, _TimedBatch.of(batch, "other"), layout

    def timed_stars(*args, **kwargs):            # 45k star quads at the default limiting magnitude
        batch, starts, moving = real["stars"](*args, **kwargs)
        return _TimedBatch.of(batch, "sky"), starts, _TimedBatch.of(moving, "sky")
    overlays._overlay_geometry = timed_geometry
    overlays._marker_batch = lambda shader: _TimedBatch.of(real["markers"](shader), "other")   # the markers' quads
    sky._sphere_batch = lambda *args, **kwargs: _TimedBatch.of(real["sphere"](*args, **kwargs), "sky")
    sky._star_batch = timed_stars
    try:
        _draw_cpu(rep, quick, draw_scene, build_scene, gpu)
    finally:
        batches.body_batch, batches.term_batch = real["body"], real["term"]
        overlays._overlay_geometry, overlays._marker_batch = real["geometry"], real["markers"]
        sky._sphere_batch, sky._star_batch = real["sphere"], real["stars"]


def _timed_draw(draw_scene, scene, dg, view, proj, frame):
    """(seconds less every timed draw, seconds inside the terms', overlays' and sky's draws) of one draw_scene
    call."""
    _TimedBatch.spent.update(body=0.0, term=0.0, other=0.0, sky=0.0)
    t0 = time.perf_counter()
    draw_scene(scene, dg, view, proj, frame=frame)
    t = time.perf_counter() - t0
    spent = _TimedBatch.spent
    return t - sum(spent.values()), spent["term"] + spent["other"] + spent["sky"]


def _machine_speed():
    """(ms for 100,000 NumPy adds of 3-vectors, ms for a 200,000-step Python loop), the least of 5: how fast
    this machine runs small-object Python right now (it moved by 1.6x during one session here)."""
    a = np.ones(3)
    adds, loops = [], []
    for _ in range(5):
        t0 = time.perf_counter()
        for _ in range(100_000):
            a + a
        adds.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        total = 0
        for i in range(200_000):
            total += i * i
        loops.append(time.perf_counter() - t0)
    return min(adds) * 1000, min(loops) * 1000


def _draw_cpu(rep, quick, draw_scene, build_scene, gpu):
    from gluniverse_addon.draw.frame_state import WINDOW_FRAMES as window
    speed_before = _machine_speed()
    calls = 2 if smoking() else 20 if quick else 100
    rounds = 1 if quick else 8                   # noise on a shared machine only adds time: the least median
    scenes = [(textures, label, opts) for textures in (True, False)
              for label, opts in (("compressed", {}), ("true, focus Sun", {"scale": "true"}),
                                  ("true, focus Earth", {"scale": "true", "focus": "Earth"}))]
    if smoking():
        scenes = scenes[::3]                     # compressed, with and without textures
    same_medians, new_medians, moving, terms, n_bodies = ({i: [] for i in range(len(scenes))} for _ in range(5))
    # Round by round over the scenes (each scene built again for its round): a slow spell of this machine,
    # seconds long, then spoils one round of several scenes, not every round of one.
    for r in range(rounds):
        for i, (textures, label, opts) in enumerate(scenes):
            # Frames to 450: every round's window of new frames lies inside the animation (past its end the
            # keys hold still and a frame would repeat the last one's positions).
            scene = build_scene("solar_system", textures=textures, frame_end=450, **opts)
            n_bodies[i] = sum(1 for ob in scene.objects if ob.type == "MESH")
            off = gpu.types.GPUOffScreen(16, 16, format="RGBA32F")      # 256 pixels: the GPU part is negligible
            with off.bind():
                fb = gpu.state.active_framebuffer_get()
                scene.frame_set(scene.frame_start)
                dg = scene.view_layers[0].depsgraph
                same = []
                for k in range(calls + 1):
                    frame = scene.frame_current
                    view, proj = camera(scene, dg, 16, 16, frame)
                    t, t_terms = _timed_draw(draw_scene, scene, dg, view, proj, frame)
                    fb.read_color(0, 0, 1, 1, 4, 0, "FLOAT")
                    if k:
                        same.append(t)
                        terms[i].append(t_terms)
                fresh = []
                for k in range(2 if smoking() else 2 * window):   # two whole windows of the per-frame ephemeris
                    frame = window * (scene.frame_start // window + 1 + 2 * (r % 3)) + k
                    scene.frame_set(frame)
                    dg = scene.view_layers[0].depsgraph
                    view, proj = camera(scene, dg, 16, 16, frame)
                    fresh.append(_timed_draw(draw_scene, scene, dg, view, proj, frame)[0])
                    fb.read_color(0, 0, 1, 1, 4, 0, "FLOAT")
            off.free()
            same_medians[i].append(statistics.median(same) * 1000)
            new_medians[i].append(statistics.median(fresh) * 1000)
            moving[i] += fresh
    rows, cpu = [], {}
    for i, (textures, label, opts) in enumerate(scenes):
        a, b = min(same_medians[i]), min(new_medians[i])
        mean, worst = statistics.mean(moving[i]) * 1000, max(moving[i]) * 1000
        name = f"{label}, {'textures (default)' if textures else 'no textures'}"
        cpu[name] = max(a, b)
        spread = f" ({max(new_medians[i]):.2f})" if rounds > 1 else ""
        rows.append((name, n_bodies[i], f"{a:.2f}", f"{b:.2f}{spread}", f"{mean:.2f} (worst {worst:.1f})",
                     f"{statistics.median(terms[i]) * 1000:.2f}", "met" if max(a, b) <= 1.5 else "not met"))
    rep.headline["draw_cpu_ms"] = max(cpu.values())
    speed_after = _machine_speed()
    rep.table("draw_scene(): CPU cost per call",
              f"solar_system with its textures (the default: the catalogue sky is drawn) and without (the Stars "
              f"sphere's flat colour), draw_scene() into a 16 x 16 offscreen, timed until it returns, less the time "
              f"inside the draw calls of the bodies, of the rings' and the atmosphere's meshes, of the overlays' "
              f"lines and markers and of the sky's background sphere and stars (llvmpipe does the vertex work there, "
              f"on the CPU, where a GPU would, and the first draw of a new vertex buffer waits there for the draws "
              f"queued before it; the GPU is synchronised outside the timing; the terms', overlays' and sky's draws "
              f"are shown apart). {rounds} round(s) per scene, taken in turn over the scenes (a scene is built "
              f"again for each), each the median of {calls} calls on one frame (viewport redraws) and of {2 * window} calls each on a new frame (playback over two {window}-frame "
              f"windows of the per-frame ephemeris, a round's windows new to it, so the mean carries their share "
              f"of the windows' cost and the worst call is a window's first); the table gives the least of the "
              f"rounds' medians (in brackets the greatest): on this shared 2-core machine the same code's median "
              f"moves by up to 1.8x between runs, and noise only adds time. The machine's speed at the start and "
              f"the end of this section: 100,000 NumPy adds of 3-vectors {speed_before[0]:.0f} and "
              f"{speed_after[0]:.0f} ms, a 200,000-step Python loop {speed_before[1]:.1f} and {speed_after[1]:.1f} ms "
              f"(68 and 18 ms when it ran fastest, 2026-12-17). Goal: at most 1.5 ms per call in every scale "
              f"(medians).",
              ["scene", "bodies", "ms, same frame", "ms, new frame each call", "new frame: mean ms",
               "terms', overlays' and sky's draws (excluded), ms", "goal"], rows,
              f"worst median {max(cpu.values()):.2f} ms per call; a 60 Hz viewport has 16 ms per frame.")
