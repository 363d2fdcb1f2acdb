"""OpenEXR bytes in NumPy and zlib: scanline RGBA, half or float, ZIP compression, linear light.

The file layout (OpenEXR's "Technical Introduction" and "OpenEXR File Layout"): the magic number and
version, a header of named attributes ending in a zero byte, one 64-bit offset per chunk, then chunks of
16 scanlines, each `int32 y, int32 size, data`.  A chunk's data holds each scanline's channels in
alphabetical order (A, B, G, R); ZIP compression splits the bytes into even and odd halves, stores each
byte as the difference to the one before plus 128 (mod 256) and deflates the result; a chunk that would
not shrink is stored raw.  Row 0 of the file is the top of the frame.
"""
import struct
import zlib

import numpy as np

from .frame_files import read_regular

MAGIC = 20000630
ZIP_COMPRESSION, ZIP_LINES = 3, 16
NO_COMPRESSION = 0
CHANNELS = "ABGR"                                     # the file's order: alphabetical
PIXEL_TYPES = {16: (1, np.dtype("<f2")), 32: (2, np.dtype("<f4"))}   # HALF, FLOAT


def _attribute(name, kind, value):
    return name.encode() + b"\0" + kind.encode() + b"\0" + struct.pack("<i", len(value)) + value


def _header(width, height, pixel_type):
    channels = b"".join(c.encode() + b"\0" + struct.pack("<iB3xii", pixel_type, 0, 1, 1) for c in CHANNELS) + b"\0"
    window = struct.pack("<iiii", 0, 0, width - 1, height - 1)
    return b"".join([
        struct.pack("<ii", MAGIC, 2),
        _attribute("channels", "chlist", channels),
        _attribute("compression", "compression", bytes([ZIP_COMPRESSION])),
        _attribute("dataWindow", "box2i", window),
        _attribute("displayWindow", "box2i", window),
        _attribute("lineOrder", "lineOrder", b"\0"),
        _attribute("pixelAspectRatio", "float", struct.pack("<f", 1.0)),
        _attribute("screenWindowCenter", "v2f", struct.pack("<ff", 0.0, 0.0)),
        _attribute("screenWindowWidth", "float", struct.pack("<f", 1.0)),
        b"\0"])


def _zip(raw):
    """OpenEXR's ZIP chunk coding of the bytes `raw` (a uint8 array)."""
    half = (raw.size + 1) // 2
    t = np.empty_like(raw)
    t[:half], t[half:] = raw[0::2], raw[1::2]
    d = np.empty_like(t)
    d[0] = t[0]
    np.subtract(t[1:], t[:-1], out=d[1:])
    d[1:] += np.uint8(128)
    return zlib.compress(memoryview(d), 1)


def _unzip(data, size):
    d = np.frombuffer(zlib.decompress(data, bufsize=size), np.uint8)
    if d.size != size:
        raise ValueError("wrong amount of image data")
    t = d.copy()
    t[1:] -= np.uint8(128)
    t = np.cumsum(t, dtype=np.uint8)                     # undo the differences, mod 256
    half = (size + 1) // 2
    raw = np.empty_like(t)
    raw[0::2], raw[1::2] = t[:half], t[half:]
    return raw


def encode_exr(px, depth=16):
    """EXR bytes of linear float RGBA (h, w, 4), row 0 at the bottom (render_pixels' layout): no view
    transform, no clamping; `depth` 16 (half) or 32 (float)."""
    pixel_type, dtype = PIXEL_TYPES[depth]
    h, w, _ = px.shape
    planes = np.ascontiguousarray(px[::-1][..., [3, 2, 1, 0]].transpose(0, 2, 1), dtype=dtype)   # (h, ABGR, w)
    header = _header(w, h, pixel_type)
    starts = range(0, h, ZIP_LINES)
    chunks = []
    for y in starts:
        raw = planes[y:y + ZIP_LINES].reshape(-1).view(np.uint8)
        data = _zip(raw)
        if len(data) >= raw.size:
            data = raw.tobytes()
        chunks.append(struct.pack("<ii", y, len(data)) + data)
    offsets, pos = [], len(header) + 8 * len(chunks)
    for c in chunks:
        offsets.append(pos)
        pos += len(c)
    return b"".join([header, struct.pack(f"<{len(offsets)}Q", *offsets), *chunks])


def _read_header(data):
    """(attributes as {name: (type, bytes)}, position after the header); ValueError if malformed."""
    if len(data) < 8 or struct.unpack("<i", data[:4])[0] != MAGIC:
        raise ValueError("not an EXR")
    (version,) = struct.unpack("<i", data[4:8])
    if version & 0xFF != 2 or version & 0x1A00:          # tiled, deep or multipart (long names are fine)
        raise ValueError("not a single-part scanline EXR")
    attrs, pos = {}, 8
    while True:
        end = data.find(b"\0", pos)
        if end < 0:
            raise ValueError("truncated header")
        if end == pos:
            return attrs, pos + 1
        name = data[pos:end].decode("latin-1")
        kind_end = data.find(b"\0", end + 1)
        if kind_end < 0 or kind_end + 5 > len(data):
            raise ValueError("truncated header")
        kind = data[end + 1:kind_end].decode("latin-1")
        (size,) = struct.unpack("<i", data[kind_end + 1:kind_end + 5])
        value = data[kind_end + 5:kind_end + 5 + size]
        if size < 0 or len(value) < size:
            raise ValueError("truncated header")
        attrs[name] = (kind, value)
        pos = kind_end + 5 + size


def _layout(attrs):
    """(width, height, {channel: dtype}, compression) of a header this module can read."""
    for name in ("channels", "compression", "dataWindow"):
        if name not in attrs:
            raise ValueError(f"no {name} in the header")
    x0, y0, x1, y1 = struct.unpack("<iiii", attrs["dataWindow"][1][:16])
    if x1 < x0 or y1 < y0:
        raise ValueError("bad dataWindow")
    chlist, channels, pos = attrs["channels"][1], {}, 0
    while pos < len(chlist) and chlist[pos] != 0:
        end = chlist.index(b"\0", pos)
        pixel_type, _, xs, ys = struct.unpack("<iB3xii", chlist[end + 1:end + 17])
        dtype = {pt: dt for pt, dt in PIXEL_TYPES.values()}.get(pixel_type)
        if dtype is None or (xs, ys) != (1, 1):
            raise ValueError("a channel this reader does not know")
        channels[chlist[pos:end].decode("latin-1")] = dtype
        pos = end + 17
    compression = attrs["compression"][1][0]
    if compression not in (NO_COMPRESSION, ZIP_COMPRESSION):
        raise ValueError(f"compression {compression} is not one this reader knows")
    return x1 - x0 + 1, y1 - y0 + 1, channels, compression


def _chunks(data):
    """Yield (first scanline, lines, raw bytes) of every chunk, checking offsets, sizes and zlib."""
    attrs, pos = _read_header(data)
    w, h, channels, compression = _layout(attrs)
    per_chunk = ZIP_LINES if compression == ZIP_COMPRESSION else 1
    n = -(-h // per_chunk)
    if len(data) < pos + 8 * n:
        raise ValueError("truncated offset table")
    offsets = struct.unpack(f"<{n}Q", data[pos:pos + 8 * n])
    row_bytes = w * sum(dt.itemsize for dt in channels.values())
    end = pos + 8 * n
    for i, off in enumerate(offsets):
        if off < end or off + 8 > len(data):
            raise ValueError("truncated")
        y, size = struct.unpack("<ii", data[off:off + 8])
        lines = min(per_chunk, h - i * per_chunk)
        if y != i * per_chunk or size < 0 or off + 8 + size > len(data):
            raise ValueError("truncated" if off + 8 + size > len(data) else "bad chunk")
        body, expected = data[off + 8:off + 8 + size], lines * row_bytes
        if size == expected:
            raw = np.frombuffer(body, np.uint8)
        else:
            try:
                raw = _unzip(body, expected)
            except zlib.error:
                raise ValueError("corrupt image data") from None
        end = max(end, off + 8 + size)
        yield (w, h, channels), y, lines, raw
    if end != len(data):
        raise ValueError("data after the last chunk")


def exr_problem(path, size=None):
    """None if `path` is a regular file holding one complete RGBA EXR (of `size` = (w, h) if given),
    else why not.  Checks the header, the offset table and every chunk's size and zlib stream (EXR
    has no checksum of its own: a flipped bit inside a chunk stored raw would go unseen)."""
    data, problem = read_regular(path)
    if problem:
        return problem
    try:
        for (w, h, channels), *_ in _chunks(data):
            if sorted(channels) != sorted(CHANNELS):
                return "not RGBA"
            if size is not None and (w, h) != tuple(size):
                return f"is {w}x{h}, not {size[0]}x{size[1]}"
    except ValueError as exc:
        return str(exc)
    return None


def decode_exr(path, layer=""):
    """Linear float32 RGBA (h, w, 4), row 0 at the bottom, of an EXR this module can read: the channels
    R, G, B, A, or of a multilayer file's `layer` (e.g. 'ViewLayer.Combined.')."""
    names = [layer + c for c in "RGBA"]
    data, problem = read_regular(path)
    if problem:
        raise ValueError(f"{path}: {problem}")
    out = None
    for (w, h, channels), y, lines, raw in _chunks(data):
        if out is None:
            if not set(names) <= set(channels):
                raise ValueError(f"{path}: no channels {', '.join(names)}")
            out = np.empty((h, w, 4), np.float32)
        pos = 0
        for line in range(lines):
            for name in sorted(channels):
                dt = channels[name]
                row = raw[pos:pos + w * dt.itemsize].view(dt)
                pos += w * dt.itemsize
                if name in names:
                    out[h - 1 - (y + line), :, names.index(name)] = row
    return out
