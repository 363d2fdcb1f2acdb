"""Speed against error, measured on this machine: one command, one report.

    python scripts/bench.py --write-docs          # full run: docs/benchmarks.md, docs/bench_*.png, README numbers
    python scripts/bench.py --quick               # a few minutes on 2 cores, into a scratch directory
    python scripts/bench.py --smoke --out DIR     # the smoke test's form: quick sizes, every timing once
    python scripts/bench.py --only bench_kepler   # some sections (comma list)

Every benchmark is a ratio against a baseline measured in the same run, the median of several
repetitions.  Only a full run with --write-docs rewrites the README's numbers block (between
<!-- bench:start --> and <!-- bench:end -->); nothing touches docs/ without --write-docs.

The sections live one module per benchmark, scripts/bench_<topic>.py: each function
bench_<name>(rep, quick, plot) there is a section (benchkit.py has what they share).  The report's
own modules come in REPORT_ORDER; any other scripts/bench_*.py is found and run after them (its
failure is reported in its section, the rest still runs).
"""
from __future__ import annotations

import argparse
import datetime
import importlib
import os
import platform
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

SCRIPTS = Path(__file__).resolve().parent
if str(SCRIPTS) not in sys.path:
    sys.path.insert(0, str(SCRIPTS))

from benchkit import ROOT, Report, smoke  # noqa: E402

REPORT_ORDER = ("bench_lighting", "bench_kepler", "bench_positions", "bench_keyframes", "bench_build",
                "bench_tessellation", "bench_rendering", "bench_engine", "bench_draw_cpu", "bench_matrices",
                "bench_render_cli")


def _failed_import(exc):
    def section(rep, quick, plot):
        raise exc
    return section


def sections():
    """{section name: (function, one of the report's own)} in report order: the modules of REPORT_ORDER,
    then every other scripts/bench_*.py by name, each module's bench_* functions in source order (a
    standalone module with only a main() adds none; one that fails to import is a failed section)."""
    names = list(REPORT_ORDER) + sorted(p.stem for p in SCRIPTS.glob("bench_*.py") if p.stem not in REPORT_ORDER)
    out = {}
    for name in names:
        try:
            module = importlib.import_module(name)
        except Exception as exc:          # noqa: BLE001  (another module's: reported in its section)
            if name in REPORT_ORDER:
                raise
            out[name] = (_failed_import(exc), False)
            continue
        found = [f for key, f in vars(module).items()
                 if key.startswith("bench_") and callable(f) and getattr(f, "__module__", None) == name]
        for f in sorted(found, key=lambda f: f.__code__.co_firstlineno):
            out[f.__name__] = (f, name in REPORT_ORDER)
    return out


# ----------------------------------------------------------------------------- report

def machine():
    import bpy
    import gpu
    cpu = platform.processor() or "unknown CPU"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return (f"- Date: {datetime.date.today().isoformat()}\n- CPU: {cpu}, {os.cpu_count()} cores\n"
            f"- OpenGL: {gpu.platform.renderer_get()}, {gpu.platform.version_get()}\n"
            f"- Blender: {bpy.app.version_string} (bpy module), Python {platform.python_version()}, "
            f"NumPy {np.__version__}\n")


def readme_block(rep):
    h = rep.headline
    lines = [f"- GPU lighting vs float64 reference: worst error/tolerance {h['lighting_worst_ratio']:.3f}; "
             f"GPU path {h['lighting_speedup']:.1f}x the NumPy reference's samples/s.",
             f"- Kepler solver: worst {h['kepler_worst']:.1e} rad against 40-digit mpmath, up to e = 1 - 1e-9.",
             f"- Moon against DE421 (1900-2050): {h['moon_max_arcsec']:.1f} arcsec max.",
             f"- `solar_system`, {h['build_frames']:,} frames: built in {h['build_seconds']:.2f} s, "
             f"{h['build_speedup']:.0f}x faster than keyframe_insert on every frame; true scale (focus Earth) "
             f"{h['true_build_ratio']:.1f}x the compressed build time.",
             f"- Keys for {h['keys_frames']:,} frames: {h['keys_hermite']:,} Hermite key values against "
             f"{h['keys_linear']:,} LINEAR, worst position {h['keys_worst']:.2f} of the budget as Blender evaluates it.",
             f"- GL_UNIVERSE `render()` at {h['engine_res']} ({h['gl_samples']} antialiasing samples): "
             f"{h['gl_render_ms']:.0f} ms, {h['gl_vs_workbench']:.1f}x faster than Workbench and "
             f"{h['gl_vs_eevee']:.1f}x faster than EEVEE (1 sample); with no antialiasing on either side "
             f"{h['gl1_vs_workbench1']:.1f}x Workbench and {h['gl1_vs_eevee']:.1f}x EEVEE; "
             f"`draw_scene()` at most {h['draw_cpu_ms']:.2f} ms of CPU per call.",
             f"- `render.py --engine gl` at {h['cli_res']}: {h['cli_fps']:.1f} frames/s, {h['cli_ratio']:.2f}x the "
             "draw + readback + PNG floor.",
             f"- GL_UNIVERSE renders the heliocentric scene at {h['gl_fps']:.1f} frames/s ({h['render_res']})."]
    return "\n".join(lines) + "\n"


def update_readme(rep, readme):
    """Rewrite README's block between the bench markers (the only README edit the benchmark makes)."""
    text = readme.read_text()
    start, end = "<!-- bench:start -->", "<!-- bench:end -->"
    if start in text and end in text:
        head, rest = text.split(start, 1)
        _, tail = rest.split(end, 1)
        readme.write_text(f"{head}{start}\n{readme_block(rep)}{end}{tail}")


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="smaller sizes, fewer repetitions (a few minutes)")
    p.add_argument("--smoke", action="store_true",
                   help="quick sizes and every timing once: checks that every section runs (implies --quick)")
    p.add_argument("--write-docs", action="store_true",
                   help="write docs/benchmarks.md and docs/bench_*.png; with a full run also README's numbers")
    p.add_argument("--out", type=Path, default=None,
                   help="where benchmarks.md and the plots go (default: docs/ with --write-docs, "
                        "else a new scratch directory)")
    p.add_argument("--no-readme", action="store_true", help="never rewrite the README's numbers block")
    p.add_argument("--no-plots", action="store_true")
    p.add_argument("--only", default=None, help="comma list of sections to run (bench_* functions of scripts/bench_*.py)")
    args = p.parse_args(argv)
    args.quick = args.quick or args.smoke
    return args


def output_plan(args):
    """(output directory, whether README's block is rewritten): docs/ and README only on request,
    README only from a full run."""
    if args.out is not None:
        out = args.out
    elif args.write_docs:
        out = ROOT / "docs"
    else:
        out = Path(tempfile.mkdtemp(prefix="gl-universe-bench-"))
    readme = args.write_docs and not args.quick and not args.no_readme and args.only is None
    return out, readme


def main(argv=None):
    args = parse_args(argv)
    out, readme = output_plan(args)
    import bpy  # noqa: F401
    import matplotlib
    matplotlib.use("Agg")
    from gluniverse_addon.draw import gpu_context
    gpu_context.ensure()
    smoke(args.smoke)
    rep = Report()
    t0 = time.perf_counter()
    found = sections()
    names = tuple(found) if args.only is None else tuple(args.only.split(","))
    unknown = [n for n in names if n not in found]
    if unknown:
        raise SystemExit(f"bench: --only: unknown section {unknown[0]!r} (known: {', '.join(found)})")
    for name in names:
        t = time.perf_counter()
        fn, own = found[name]
        if own:
            fn(rep, args.quick, not args.no_plots)
        else:
            try:                          # another module's section: report its failure, keep the rest
                fn(rep, args.quick, not args.no_plots)
            except Exception as exc:      # noqa: BLE001
                rep.sections.append(f"## {name}\n\nnot measured: {type(exc).__name__}: {exc}\n")
        print(f"{name}: {time.perf_counter() - t:.1f} s", flush=True)
    out.mkdir(parents=True, exist_ok=True)
    for name, fig in rep.plots:
        fig.tight_layout()
        fig.savefig(out / name, dpi=110)
    plots = "\n".join(f"![{n}]({n})" for n, _ in rep.plots)
    mode = "smoke" if args.smoke else "quick" if args.quick else "full"
    flags = " --smoke" if args.smoke else " --quick" if args.quick else ""
    doc = (f"# Benchmarks: speed against error\n\nWritten by `python scripts/bench.py{flags}"
           f"{' --write-docs' if args.write_docs else ''}` ({mode} run, {time.perf_counter() - t0:.0f} s). Ratios are "
           "against a baseline measured in the same run; times are medians. The machine is shared (2 cores, "
           "other work running), so absolute times move between runs; the ratios within one run are the result."
           f"\n\n{machine()}\n" + "\n".join(rep.sections) + f"\n## Plots\n\n{plots}\n")
    (out / "benchmarks.md").write_text(doc)
    if readme:
        update_readme(rep, ROOT / "README.md")
    print(f"wrote {out / 'benchmarks.md'}{' and README.md' if readme else ''} in {time.perf_counter() - t0:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
