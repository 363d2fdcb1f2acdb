"""Linear light to 8-bit sRGB as Blender's Standard view transform and float-to-byte dither do it."""
import numpy as np


def blender_dither(width, height, intensity):
    """Blender's float-to-byte dither for a width x height frame, in 8-bit levels, rows top-down,
    shape (h, w, 4) with 0 on alpha; None when intensity is 0.

    What imbuf adds before rounding (float_to_byte_dither_v4): a triangle-distributed value in
    [-1, 1) from the iqint3 hash of the integer pixel position (Jarzynski & Olano, "Hash Functions
    for GPU Rendering", JCGT 9(3), 2020), times 0.0033 times scene.render.dither_intensity.
    Checked against save_render in tests/test_render_cli_pixels.py.
    """
    if not intensity:
        return None
    y, x = np.mgrid[0:height, 0:width].astype(np.uint32)          # y = 0 is the bottom row in imbuf
    k = np.uint32(1103515245)
    with np.errstate(over="ignore"):
        qx = k * ((x >> np.uint32(1)) ^ y)
        qy = k * ((y >> np.uint32(1)) ^ x)
        n = k * (qx ^ (qy >> np.uint32(3)))
    v = n.astype(np.float32) * np.float32(2.0 / 4294967295.0) - np.float32(1.0)
    tri = np.sign(v) * (np.float32(1.0) - np.sqrt(np.float32(1.0) - np.abs(v)))
    out = np.zeros((height, width, 4), np.float32)
    out[..., :3] = (tri[::-1] * np.float32(0.0033 * 255.0 * intensity))[..., None]
    return out


_SRGB_T = np.float32(0.0031308)                                  # where the sRGB curve turns linear
_SRGB_B_T = np.power(_SRGB_T, np.float32(1.0 / 2.4)) * np.float32(1.055 * 255.0)


def linear_to_srgb8(px, dither=None, scratch=None):
    """Linear float RGBA (h, w, 4), row 0 at the bottom -> 8-bit sRGB (h, w, 4), row 0 at the top.

    The piecewise sRGB curve (IEC 61966-2-1) that Blender's Standard view transform applies,
    clamped to [0, 1] (NaN -> 0), plus `dither` (blender_dither()), rounded half up and clamped
    like Blender's float-to-byte conversion; alpha stays linear.  Branch-free in float32:
    f(x) = 12.92 min(x, t) + (1.055 max(x, t)^(1/2.4) - 0.055) - f(t), both pieces meeting at t.
    `scratch`: two float32 arrays of px's shape to reuse between frames.
    """
    x, lin = scratch if scratch is not None else (np.empty(px.shape, np.float32), np.empty(px.shape, np.float32))
    np.fmax(px[::-1], np.float32(0.0), out=x)       # fmax maps NaN to 0
    np.minimum(x, np.float32(1.0), out=x)
    alpha = x[..., 3] * np.float32(255.0) + np.float32(0.5)
    np.minimum(x, _SRGB_T, out=lin)
    lin *= np.float32(12.92 * 255.0)
    np.maximum(x, _SRGB_T, out=x)
    np.power(x, np.float32(1.0 / 2.4), out=x)
    x *= np.float32(1.055 * 255.0)
    x += lin
    x += np.float32(0.5) - _SRGB_B_T
    if dither is not None:
        x += dither
        np.maximum(x, np.float32(0.0), out=x)
        np.minimum(x, np.float32(255.5), out=x)
    x[..., 3] = alpha
    return x.astype(np.uint8)                       # truncation: floor(255 v + 0.5)
