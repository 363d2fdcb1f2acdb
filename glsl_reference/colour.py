"""sRGB transfer function (IEC 61966-2-1) and 8-bit encoding, float64."""
import numpy as np


def linear_to_srgb(c):
    c = np.clip(np.asarray(c, dtype=np.float64), 0.0, 1.0)
    return np.where(c <= 0.0031308, 12.92 * c, 1.055 * np.power(c, 1 / 2.4) - 0.055)


def to_8bit(c):
    """Linear colour to 8-bit sRGB levels (round to nearest)."""
    return np.floor(linear_to_srgb(c) * 255.0 + 0.5).astype(np.uint8)
