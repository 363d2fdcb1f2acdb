"""A process that uses the add-on ends by itself with exit status 0 on every installed Blender (bpy module):
after register/unregister, after a build, a GL frame and unregister, and after a build and a frame with the
add-on still registered (Blender quitting with it enabled); with no "Not freed memory blocks" report and no
freeing after Blender's leak detector.  bpy 5.0.1 is the project's .venv; 4.2 and 4.5 are tested where
`scripts/run matrix --install-only` made their venvs (.venv-matrix/), else skipped.

Also checked without a subprocess: no function a PropertyGroup holds keeps the `bpy` module in its globals
(bpy 4.2 keeps PropertyGroup classes forever, and bpy then is never freed: docs/drawing.md, "Teardown")."""
import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
INTERPRETERS = {"5.0": ROOT / ".venv" / "bin" / "python", "4.2": ROOT / ".venv-matrix" / "4.2" / "bin" / "python",
                "4.5": ROOT / ".venv-matrix" / "4.5" / "bin" / "python"}
EXIT_LIMIT_S = 240        # a process that hangs at exit is killed here (a clean one takes seconds)
SCRIPT = """
import sys
sys.path.insert(0, {root!r})
import bpy
import gluniverse_addon
gluniverse_addon.register()
KEEP = False
{body}
if not KEEP:
    gluniverse_addon.unregister()
print("GLU script done", flush=True)
"""
FRAME = """
from gluniverse_addon.scene import build_scene
from gluniverse_addon.draw.engine import render_pixels
scene = build_scene("solar_system", frame_end=10)
scene.gl_universe.show_orbits = scene.gl_universe.show_labels = True
px = render_pixels(scene, scene.view_layers[0].depsgraph, 64, 36)
assert px[..., :3].max() > 0.1, "a black frame"
"""
CASES = {"register_unregister": "", "frame_unregister": FRAME, "frame_registered": FRAME + "KEEP = True\n"}
# pytest itself, on tests that register, draw, build and unregister the add-on (the whole suite on each version
# is what scripts/run matrix runs, its exit status counted)
PYTEST = ["-m", "pytest", "-q", "-p", "no:cacheprovider", "tests/test_ui_addon.py", "-k",
          "enable_disable or viewport_handler_lifecycle or build_operator_builds or render_animation"]


def _pg_functions():
    """(where, function) of every Python function the add-on's PropertyGroups hold: methods, property
    accessors and update callbacks of the classes and of their mixins."""
    from gluniverse_addon.scene import state
    from gluniverse_addon.ui import properties
    for cls in (*state.CLASSES, properties.GLU_PG_build):
        for klass in cls.__mro__:
            if not klass.__module__.startswith("gluniverse_addon"):
                continue
            for name, value in vars(klass).items():
                parts = (value.fget, value.fset) if isinstance(value, property) else (value,)
                for fn in parts:
                    if hasattr(fn, "__globals__"):
                        yield f"{klass.__name__}.{name}", fn
            for name, deferred in vars(klass).get("__annotations__", {}).items():
                update = getattr(deferred, "keywords", {}).get("update")
                if update is not None:
                    yield f"{klass.__name__}.{name} update", update


def test_no_propertygroup_function_keeps_the_bpy_module():
    import bpy
    found = list(_pg_functions())
    assert len(found) >= 10                      # methods, properties and the redraw callbacks are there
    holding = sorted({where for where, fn in found if any(v is bpy for v in fn.__globals__.values())})
    assert not holding, holding


def test_state_methods_imports_no_bpy():
    tree = ast.parse((ROOT / "gluniverse_addon" / "scene" / "state_methods.py").read_text())
    names = [a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names] + \
        [n.module or "" for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)]
    assert names and not [n for n in names if n.split(".")[0] in ("bpy", "gpu", "blf", "mathutils")], names


def _interpreter(version):
    python = INTERPRETERS[version]
    if python.exists():
        return python
    if version == "5.0":
        return Path(sys.executable)
    pytest.skip(f"bpy {version} is not installed (scripts/run matrix --install-only)")


def _run(args, cwd, version, case):
    try:
        return subprocess.run(args, cwd=cwd, capture_output=True, text=True, timeout=EXIT_LIMIT_S)
    except subprocess.TimeoutExpired:
        pytest.fail(f"bpy {version}, {case}: no exit within {EXIT_LIMIT_S} s (a hang at interpreter exit)")


@pytest.mark.slow
@pytest.mark.parametrize("case", [*sorted(CASES), "pytest"])
@pytest.mark.parametrize("version", sorted(INTERPRETERS))
def test_the_process_exits_0_by_itself(version, case, tmp_path):
    python = _interpreter(version)
    if case == "pytest":
        done = _run([str(python), *PYTEST], ROOT, version, case)
        assert " passed" in done.stdout and " failed" not in done.stdout, done.stdout[-2000:]
    else:
        script = tmp_path / "exit_case.py"
        script.write_text(SCRIPT.format(root=str(ROOT), body=CASES[case]))
        done = _run([str(python), str(script)], tmp_path, version, case)
        assert "GLU script done" in done.stdout, (done.stdout + done.stderr)[-2000:]
    out = done.stdout + done.stderr
    assert done.returncode == 0, f"bpy {version}, {case}: exit status {done.returncode}\n{out[-2000:]}"
    assert "Not freed memory blocks" not in out, out[-2000:]
    assert "after the leak detector" not in out, out[-2000:]
