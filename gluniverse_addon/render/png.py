"""PNG bytes without Pillow (so it also runs inside a Blender binary), and a full check of a PNG file."""
import struct
import zlib

import numpy as np

from .frame_files import read_regular

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def _chunk(kind, data):
    """One PNG chunk as a list of byte strings (length, type, data, CRC of type and data)."""
    return [struct.pack(">I", len(data)), kind, data, struct.pack(">I", zlib.crc32(data, zlib.crc32(kind)))]


def encode_png(pixels, level=1):
    """PNG bytes of 8-bit (h, w, 3|4) pixels, row 0 at the top: NumPy for the 'Up' filter, zlib.

    Needs no Pillow (so it also runs inside a Blender binary); at 1280x720 RGBA and zlib level 1
    it measured 30 ms against Pillow's 54 ms (adaptive filters) for files 0.4 % larger.
    """
    h, w, c = pixels.shape
    rows = pixels.reshape(h, w * c)
    raw = np.empty((h, 1 + w * c), dtype=np.uint8)
    raw[:, 0] = 2                                        # filter type 2: Up
    raw[0, 1:] = rows[0]
    np.subtract(rows[1:], rows[:-1], out=raw[1:, 1:])    # mod 256 in uint8
    ihdr = struct.pack(">IIBBBBB", w, h, 8, 6 if c == 4 else 2, 0, 0, 0)
    idat = zlib.compress(memoryview(raw).cast("B"), level)
    return b"".join([PNG_SIGNATURE, *_chunk(b"IHDR", ihdr), *_chunk(b"IDAT", idat), *_chunk(b"IEND", b"")])


def png_problem(path, size=None):
    """None if `path` is a regular file holding one complete PNG (of `size` = (w, h) if given),
    else why not.  Checks every chunk CRC, IHDR, the whole zlib stream and IEND; needs no Pillow."""
    data, problem = read_regular(path)
    if problem:
        return problem
    if not data.startswith(PNG_SIGNATURE):
        return "not a PNG"
    pos, ihdr, idat, ended = len(PNG_SIGNATURE), None, [], False
    while pos < len(data):
        if len(data) - pos < 12:
            return "truncated"
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if length > 2**31 - 1 or len(body) < length or len(data) < pos + 12 + length:
            return "truncated"
        (crc,) = struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])
        if zlib.crc32(kind + body) != crc:
            return f"bad CRC in {kind.decode('latin-1')!r}"
        pos += 12 + length
        if ihdr is None and kind != b"IHDR":
            return "no IHDR first"
        if kind == b"IHDR":
            if ihdr is not None or length != 13:
                return "bad IHDR"
            ihdr = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            ended = True
            break
    if not ended:
        return "truncated (no IEND)"
    if pos != len(data):
        return "data after IEND"
    w, h, depth, colour, _, _, interlace = ihdr
    channels = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}.get(colour)
    if channels is None or w == 0 or h == 0:
        return "bad IHDR"
    if size is not None and (w, h) != tuple(size):
        return f"is {w}x{h}, not {size[0]}x{size[1]}"
    stride = 1 + (w * channels * depth + 7) // 8
    expected = h * stride if interlace == 0 else None
    z = zlib.decompressobj()
    try:
        raw = z.decompress(b"".join(idat), (expected or 2**31 - 1) + 1)
    except zlib.error:
        return "corrupt image data"
    if not z.eof:
        return "truncated image data"
    if expected is not None:
        if len(raw) != expected:
            return "wrong amount of image data"
        if max(raw[::stride]) > 4:
            return "bad row filter"
    return None
