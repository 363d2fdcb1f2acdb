"""Plain-float 3-vectors for the draw's per-frame path, where a NumPy call on three numbers costs more than
the arithmetic on them."""
from __future__ import annotations

import numpy as np


def xyz(v) -> tuple:
    """v as a tuple of three Python floats: v itself when it is one, else through a float64 array (any
    sequence or array of 3 numbers; None becomes NaN).  Any other shape gives the empty tuple, which the
    callers reject."""
    if type(v) is tuple and len(v) == 3 and type(v[0]) is float and type(v[1]) is float and type(v[2]) is float:
        return v
    a = np.asarray(v, dtype=np.float64)
    return tuple(a.tolist()) if a.shape == (3,) else ()
