"""The eclipse-shadow contract's uniform block (shaders/shadows.glsl), declared for the shaders that sample it."""
from __future__ import annotations

from .shader_source import source


def declare_shadow_block(info, slot):
    """Declare the GluShadows struct and bind the block `shadows` at `slot` of a create-info.

    The struct comes from shadows.glsl itself (its include guard keeps a later
    `#include "shadows.glsl"` in the fragment source from declaring it twice)."""
    text = source("shadows.glsl")
    info.typedef_source(text[: text.index("#ifndef GLU_SHADOWS_FUNCTIONS")])
    info.uniform_buf(slot, "GluShadows", "shadows")
