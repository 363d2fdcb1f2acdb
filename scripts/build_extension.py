"""Assemble and validate the extension zip: manifest + add-on package + textures -> dist/.

Uses Blender's own extension tool, shipped inside the bpy wheel
(scripts/addons_core/bl_pkg/cli/blender_ext.py); no Blender binary is needed.
Prints the path of the zip.
"""
from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def blender_ext_tool() -> Path:
    import bpy
    tool = Path(bpy.utils.system_resource("SCRIPTS")) / "addons_core" / "bl_pkg" / "cli" / "blender_ext.py"
    if not tool.is_file():
        raise SystemExit(f"build_extension: Blender's extension tool not found at {tool}")
    return tool


def stage(dest: Path) -> Path:
    """Lay out the extension's source directory: manifest at the top, the package's files, textures."""
    if dest.exists():
        shutil.rmtree(dest)
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc")
    shutil.copytree(ROOT / "gluniverse_addon", dest, ignore=ignore)
    shutil.copy2(ROOT / "blender_manifest.toml", dest / "blender_manifest.toml")
    if (ROOT / "textures").is_dir():
        # textures/local/ holds the maps made on this machine whose licence does not allow redistribution.
        shutil.copytree(ROOT / "textures", dest / "textures", ignore=ignore)
        shutil.rmtree(dest / "textures" / "local", ignore_errors=True)
    return dest


def build(out_dir: Path = ROOT / "dist", stage_dir: Path = ROOT / "build_stage" / "gl_universe") -> Path:
    tool = blender_ext_tool()
    src = stage(stage_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    for command in (["validate", str(src)], ["build", "--source-dir", str(src), "--output-dir", str(out_dir)]):
        run = subprocess.run([sys.executable, str(tool), *command], capture_output=True, text=True)
        if run.returncode != 0:
            raise SystemExit(f"build_extension: blender_ext.py {command[0]} failed:\n{run.stdout}{run.stderr}")
    zips = sorted(out_dir.glob("gl_universe-*.zip"), key=lambda p: p.stat().st_mtime)
    return zips[-1]


if __name__ == "__main__":
    print(build())
