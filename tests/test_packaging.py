"""The extension zip validates, installs, registers, unregisters and renders (isolated user dir)."""
import os
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "scripts"))


@pytest.fixture(scope="module")
def extension_zip(tmp_path_factory):
    import build_extension
    out = tmp_path_factory.mktemp("dist")
    return build_extension.build(out, tmp_path_factory.mktemp("stage") / "gl_universe")


@pytest.mark.slow
def test_zip_holds_the_addon_and_nothing_else(extension_zip):
    names = zipfile.ZipFile(extension_zip).namelist()
    assert "blender_manifest.toml" in names and "__init__.py" in names
    assert "shaders/lighting.glsl" in names and "core/bodies.toml" in names
    assert not any(n.startswith(("tests/", "glsl_reference/", "scripts/")) or "__pycache__" in n for n in names)
    assert "draw/gpu_context.py" in names                    # the evaluators stay in glsl_reference/gpu
    assert not any("gpu_eval" in n or "eval_" in n.rsplit("/", 1)[-1] for n in names)


@pytest.mark.slow
def test_zip_installs_cycles_and_renders(extension_zip, tmp_path):
    env = dict(os.environ, BLENDER_USER_RESOURCES=str(tmp_path / "user"))
    run = subprocess.run([sys.executable, str(ROOT / "tests" / "support" / "extension_smoke.py"), str(extension_zip)],
                         env=env, capture_output=True, text=True, timeout=300)
    assert "EXTENSION-OK bl_ext.user_default.gl_universe" in run.stdout, run.stdout[-3000:] + run.stderr[-3000:]


def test_core_imports_without_bpy():
    code = ("import sys; sys.modules['bpy'] = None; sys.modules['gpu'] = None; sys.path.insert(0, %r);"
            "import gluniverse_addon.core.ephemeris, gluniverse_addon.core.keyframes, "
            "gluniverse_addon.core.rotation, gluniverse_addon.core.lighting, gluniverse_addon.core.options, "
            "gluniverse_addon.core.paths, glsl_reference.lighting;"
            "print('pure')" % str(ROOT))
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert run.stdout.strip() == "pure", run.stderr
