"""Shared fixtures.

- Tests marked `bpy` start from an empty Blender file (read_factory_settings).
- Tests marked `shared_scene` read a scene that support.scenes.shared_scene() built once for them: no
  reset before them, so they must not change what the next reader looks at (or set it themselves).
- The session fixture `gpu_ready` makes a GPU context once (gpu_context.ensure()).
- `read_only_dir`: a directory nothing can be created in, even as root.
Core tests import no bpy at all.
"""
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))


@pytest.fixture(autouse=True)
def _blank_blend_file(request):
    marked = request.node.get_closest_marker
    if marked("shared_scene") or (marked("bpy") is None and marked("gpu") is None):
        yield
        return
    import bpy
    bpy.ops.wm.read_factory_settings(use_empty=True)
    yield


@pytest.fixture(scope="session")
def gpu_ready():
    from gluniverse_addon.draw import gpu_context
    gpu_context.ensure()
    return True


@pytest.fixture
def read_only_dir(tmp_path):
    """A read-only directory: a read-only bind mount as root (chmod does not stop root), else chmod."""
    d = tmp_path / "ro"
    d.mkdir()
    if os.geteuid() != 0:
        d.chmod(0o555)
        yield d
        d.chmod(0o755)
        return
    if subprocess.run(["mount", "--bind", "-o", "ro", str(d), str(d)], capture_output=True).returncode != 0:
        pytest.skip("cannot make a read-only mount here")
    try:
        yield d
    finally:
        subprocess.run(["umount", str(d)], capture_output=True)
