"""Loads GLSL from gluniverse_addon/shaders, resolving `#include "file"` lines."""
from __future__ import annotations

import re
from functools import cache
from pathlib import Path

SHADER_DIR = Path(__file__).resolve().parent.parent / "shaders"
_INCLUDE = re.compile(r'^\s*#include\s+"([^"]+)"\s*$', re.MULTILINE)


@cache
def source(name: str) -> str:
    """Text of a shader file with its includes expanded (each file at most once)."""
    seen: set[str] = set()

    def expand(file_name: str) -> str:
        if file_name in seen:
            return ""
        seen.add(file_name)
        path = SHADER_DIR / file_name
        if not path.is_file():
            raise FileNotFoundError(f"GL-Universe shader {file_name!r} not found in {SHADER_DIR}")
        text = path.read_text(encoding="utf-8")
        return _INCLUDE.sub(lambda m: expand(m.group(1)), text)

    return expand(name)
