"""The date overlay on rendered pixels: a dimmed box and white text over linear RGBA, any engine."""
import numpy as np

from ..draw.hud import BACKDROP as _BACKDROP

BACKDROP = np.float32(_BACKDROP)   # what the box keeps of the picture behind the text
TEXT = np.float32(0.9)             # the text's linear value (about 243 of 255 in sRGB)


def composite(px, lines, cov=None):
    """Put the HUD `lines` onto linear float RGBA `px` (h, w, 4), row 0 at the bottom, in place.

    cov: draw.hud.coverage()'s (x0, y0, coverage), made here when not given (it needs a GPU context)."""
    if cov is None:
        from ..draw import hud
        cov = hud.coverage(lines, px.shape[1], px.shape[0])
    if cov is None:
        return px
    x0, y0, c = cov
    region = px[y0:y0 + c.shape[0], x0:x0 + c.shape[1], :3]
    region *= BACKDROP
    region *= (1.0 - c)[..., None]
    region += (TEXT * c)[..., None]
    return px
