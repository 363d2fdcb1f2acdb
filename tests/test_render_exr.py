"""gluniverse_addon.render.exr: the EXR writer against Blender's own EXR reader, and the checker that
--skip-existing and --join trust against every truncation and damage."""
import numpy as np
import pytest

from gluniverse_addon.render import exr


def _linear(h=37, w=53, seed=3):
    rng = np.random.default_rng(seed)
    px = (rng.random((h, w, 4)) * 4.0 - 0.5).astype(np.float32)     # over 1 and below 0: no clamping
    px[..., 3] = rng.random((h, w))
    px[0, :, 0] = 1e-5                                                 # deep shadow keeps its value
    return px


@pytest.mark.bpy
@pytest.mark.parametrize("depth", [16, 32])
def test_blender_reads_our_exr_as_the_linear_pixels_we_wrote(tmp_path, depth):
    import bpy
    px = _linear()
    path = tmp_path / f"f{depth}.exr"
    path.write_bytes(exr.encode_exr(px, depth))
    img = bpy.data.images.load(str(path))
    try:
        assert tuple(img.size) == (53, 37) and img.is_float
        assert img.colorspace_settings.name in ("Linear Rec.709", "Linear", "Non-Color")
        theirs = np.empty(53 * 37 * 4, np.float32)
        img.pixels.foreach_get(theirs)                                 # Blender's rows: 0 at the bottom
    finally:
        bpy.data.images.remove(img)
    want = px if depth == 32 else px.astype(np.float16).astype(np.float32)
    assert np.array_equal(theirs.reshape(37, 53, 4), want)
    assert np.array_equal(exr.decode_exr(path), want)


def test_exr_check_accepts_whole_files_and_rejects_every_cut_and_flipped_bit(tmp_path):
    """A frame-like picture (smooth, so every chunk is deflated: zlib's Adler-32 sees a flipped bit; EXR
    itself has no checksum, so a flip inside a chunk stored raw would go unseen)."""
    y, x = np.mgrid[0:40, 0:53] / 53.0
    good = exr.encode_exr(np.dstack([x, y, x * y, np.ones_like(x)]).astype(np.float32))
    p = tmp_path / "frame.exr"
    p.write_bytes(good)
    assert exr.exr_problem(p) is None and exr.exr_problem(p, (53, 40)) is None
    assert exr.exr_problem(p, (53, 41)) == "is 53x40, not 53x41"
    for cut in list(range(0, len(good), 211)) + [len(good) - 1]:
        p.write_bytes(good[:cut])
        assert exr.exr_problem(p) is not None, cut
    table = exr._read_header(good)[1]
    for pos in (table, table + 8, len(good) // 2, len(good) - 30):     # offset table, zlib data
        bad = bytearray(good)
        bad[pos] ^= 0x5A
        p.write_bytes(bytes(bad))
        assert exr.exr_problem(p) is not None, pos
    p.write_bytes(good + b"junk")
    assert exr.exr_problem(p) == "data after the last chunk"
    assert exr.exr_problem(tmp_path / "none.exr") == "missing"
    link = tmp_path / "link.exr"
    link.symlink_to(p)
    assert exr.exr_problem(link) is not None
