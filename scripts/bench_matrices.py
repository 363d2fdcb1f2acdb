"""pyglm against NumPy for the draw routine's per-frame float64 4x4 work."""
from __future__ import annotations

import numpy as np

from benchkit import median_time


def bench_matrices(rep, quick, plot):
    """pyglm (glm.dmat4) against NumPy for the draw routine's per-frame float64 4x4 work."""
    import glm
    rng = np.random.default_rng(3)
    n = 13
    worlds = []
    for _ in range(n):
        q = np.linalg.qr(rng.normal(size=(3, 3)))[0] * rng.uniform(0.5, 2.0, 3)
        m = np.eye(4)
        m[:3, :3] = q
        m[:3, 3] = rng.normal(size=3) * 1e3
        worlds.append(m)
    cam = np.eye(4)
    cam[:3, :3] = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    cam[:3, 3] = (5.0, -40.0, 20.0)
    batch = np.stack(worlds)

    def numpy_loop():
        view = np.linalg.inv(cam)
        out = []
        for m in worlds:
            mv = view @ m
            out.append((mv, np.linalg.inv(mv[:3, :3]).T))
        return out

    def numpy_batched():
        view = np.linalg.inv(cam)
        mv = view[None] @ batch
        return mv, np.linalg.inv(mv[:, :3, :3]).transpose(0, 2, 1)

    g_worlds = [glm.dmat4(*m.T.ravel()) for m in worlds]          # glm is column-major
    g_cam = glm.dmat4(*cam.T.ravel())

    def pyglm():
        view = glm.inverse(g_cam)
        out = []
        for m in g_worlds:
            mv = view * m
            out.append((mv, glm.transpose(glm.inverse(glm.dmat3(mv)))))
        return out

    def pyglm_with_conversion():
        view = glm.inverse(glm.dmat4(*cam.T.ravel()))
        out = []
        for m in worlds:
            mv = view * glm.dmat4(*m.T.ravel())
            nm = glm.transpose(glm.inverse(glm.dmat3(mv)))
            out.append((np.array(mv, dtype=np.float64), np.array(nm, dtype=np.float64)))
        return out

    ref = numpy_loop()
    g = pyglm()
    err_mv = max(np.abs(np.array(a[0], dtype=np.float64) - b[0]).max() for a, b in zip(g, ref))
    err_n = max(np.abs(np.array(a[1], dtype=np.float64) - b[1]).max() for a, b in zip(g, ref))
    reps = 200 if quick else 2000
    timings = {}
    for label, fn in (("NumPy, per body (baseline)", numpy_loop), ("NumPy, batched (13, 4, 4)", numpy_batched),
                      ("pyglm dmat4, per body", pyglm),
                      ("pyglm dmat4, incl. conversion from/to NumPy", pyglm_with_conversion)):
        t = median_time(lambda: [fn() for _ in range(reps)], 3) / reps
        timings[label] = t
    base = timings["NumPy, per body (baseline)"]
    rows = [(k, f"{v * 1e6:.1f}", f"{base / v:.1f}x") for k, v in timings.items()]
    best = min(timings, key=timings.get)
    rep.headline["glm_speedup"] = base / timings["pyglm dmat4, per body"]
    rep.table("Per-frame matrices: pyglm against NumPy",
              f"The draw routine's float64 work for {n} bodies per frame: the camera inverse, view @ world per body, "
              "and the inverse-transpose of each model-view 3x3 (normal matrix). Agreement pyglm vs NumPy: "
              f"model-view {err_mv:.1e}, normal matrix {err_n:.1e} (max abs).",
              ["implementation", "us per frame", "speed vs NumPy per body"], rows,
              f"{best} is fastest; pyglm is {base / timings['pyglm dmat4, per body']:.1f}x NumPy per body on "
              "these 4x4 products and inverses (NumPy's per-call overhead dominates at this size); converting "
              "each matrix from and to NumPy gives part of that back, so the gain holds only where the matrices "
              "stay in glm between Blender's matrix_world and the uniform upload.")
