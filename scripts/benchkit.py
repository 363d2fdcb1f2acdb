"""What every benchmark module shares: the repository on sys.path, timing, the report, the camera.

A section is a function bench_<name>(rep, quick, plot) in a module scripts/bench_<topic>.py; it adds
its tables (rep.table), plots (rep.figure) and README numbers (rep.headline) to the report.
"""
from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

_limits = {"repeat": None}      # --smoke: every timing once


def smoke(on=True):
    """Time everything once (the smoke test's form: the code paths run, the numbers mean nothing)."""
    _limits["repeat"] = 1 if on else None


def smoking():
    """True in a --smoke run: a section may then also run fewer cases."""
    return _limits["repeat"] == 1


def median_time(fn, repeat):
    times = []
    for _ in range(min(repeat, _limits["repeat"] or repeat)):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


class Report:
    def __init__(self):
        self.sections, self.plots, self.headline = [], [], {}

    def figure(self, file_name, xlabel, ylabel):
        """A new 5 x 3 inch plot saved as docs/<file_name> with the report."""
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(5, 3))
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        self.plots.append((file_name, fig))
        return ax

    def table(self, title, intro, header, rows, choice):
        lines = [f"## {title}", "", intro, "", "| " + " | ".join(header) + " |",
                 "|" + "---|" * len(header)]
        lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
        lines += ["", f"**Default and why:** {choice}", ""]
        self.sections.append("\n".join(lines))


def camera(scene, depsgraph, w, h, frame):
    """(view, projection) float64 of the scene's camera at `frame` as the draw routine sees it."""
    cam = scene.camera.evaluated_get(depsgraph)
    proj = np.array(cam.calc_matrix_camera(depsgraph, x=w, y=h, scale_x=1.0, scale_y=1.0), dtype=np.float64)
    try:
        from gluniverse_addon.draw import frame_state
        world = frame_state.camera_world(scene, depsgraph, frame)
    except (ImportError, AttributeError):
        world = np.array(cam.matrix_world, dtype=np.float64)
    return np.linalg.inv(world), proj
