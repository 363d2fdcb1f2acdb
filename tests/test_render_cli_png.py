"""gluniverse_addon.render's building blocks, in-process and without Blender: the PNG writer and checker,
frame lists, the atomic frame file, stale temporary files."""
import errno
import importlib.util
import io
import os
import subprocess
import sys
import time
import zlib
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from gluniverse_addon.render import arguments, frame_files, png, srgb
from gluniverse_addon.render.errors import FrameError

ROOT = Path(__file__).resolve().parent.parent
_spec = importlib.util.spec_from_file_location("render_cli", ROOT / "scripts" / "render.py")
R = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(R)


def _pixels(h=37, w=53, c=4, seed=1):
    return np.random.default_rng(seed).integers(0, 256, size=(h, w, c), dtype=np.uint8)


@pytest.mark.parametrize("channels", [3, 4])
def test_png_writer_decodes_to_the_same_pixels_in_pillow(channels):
    px = _pixels(c=channels)
    img = Image.open(io.BytesIO(png.encode_png(px)))
    img.load()
    assert img.mode == ("RGBA" if channels == 4 else "RGB")
    assert np.array_equal(np.asarray(img), px)


def test_srgb_conversion_matches_the_iec_formula_and_flips_rows():
    # Independent reference: IEC 61966-2-1 encoding in float64, rounded half up.
    lin = np.linspace(-0.1, 1.2, 4001)
    ref = np.where(lin <= 0.0031308, 12.92 * lin, 1.055 * np.abs(lin) ** (1 / 2.4) - 0.055)
    ref = np.floor(np.clip(ref, 0, 1) * 255 + 0.5).astype(int)
    px = np.zeros((2, lin.size, 4), np.float32)
    px[0, :, 0] = px[0, :, 1] = px[0, :, 2] = lin          # row 0 = bottom
    px[..., 3] = 1.0
    out = srgb.linear_to_srgb8(px)
    assert out.shape == (2, lin.size, 4) and out.dtype == np.uint8
    assert np.abs(out[1, :, 0].astype(int) - ref).max() <= 1          # float32 vs float64 at ties
    assert (out[1, :, 0] != ref).mean() < 1e-3                          # only float32 ties
    assert np.all(out[0, :, :3] == 0) and np.all(out[..., 3] == 255)
    nan = np.full((1, 3, 4), np.nan, np.float32)
    assert np.all(srgb.linear_to_srgb8(nan)[..., :3] == 0)


def test_png_check_accepts_complete_files_of_the_right_size(tmp_path):
    p = tmp_path / "a.png"
    Image.fromarray(_pixels()).save(p)
    assert png.png_problem(p) is None
    assert png.png_problem(p, (53, 37)) is None
    assert "not 54x37" in png.png_problem(p, (54, 37))
    p.write_bytes(png.encode_png(_pixels(c=3)))
    assert png.png_problem(p, (53, 37)) is None


def test_png_check_rejects_every_truncation_and_any_damage(tmp_path):
    good = png.encode_png(_pixels())
    p = tmp_path / "frame.png"
    for cut in list(range(0, len(good), 97)) + [len(good) - 1, len(good) - 12]:
        p.write_bytes(good[:cut])
        assert png.png_problem(p) is not None, cut
    for pos in (20, len(good) // 2, len(good) - 20):   # one flipped bit: a CRC (or zlib) failure
        bad = bytearray(good)
        bad[pos] ^= 0x10
        p.write_bytes(bytes(bad))
        assert png.png_problem(p) is not None, pos
    p.write_bytes(good + b"junk")
    assert png.png_problem(p) == "data after IEND"
    # Valid chunks and CRCs but a zlib stream cut short: only the decompression notices.
    raw = zlib.compress(b"\x00" + b"\x00" * 12, 9)[:-4]
    import struct
    ihdr = struct.pack(">IIBBBBB", 3, 1, 8, 6, 0, 0, 0)
    p.write_bytes(b"".join([png.PNG_SIGNATURE, *png._chunk(b"IHDR", ihdr), *png._chunk(b"IDAT", raw), *png._chunk(b"IEND", b"")]))
    assert png.png_problem(p) is not None
    assert png.png_problem(tmp_path / "nothing.png") == "missing"
    assert png.png_problem(tmp_path) is not None


def test_png_check_does_not_follow_links(tmp_path):
    target = tmp_path / "real.png"
    Image.fromarray(_pixels()).save(target)
    link = tmp_path / "frame_0001.png"
    link.symlink_to(target)
    assert png.png_problem(link) is not None


def test_frame_lists_keep_huge_ranges_as_ranges():
    t0 = time.perf_counter()
    f = arguments.parse_frames("1-1048574,7,3-9")
    assert time.perf_counter() - t0 < 0.1                # nothing materialised
    assert (f.first, f.last, len(f)) == (1, 1048574, 1048574) and 500000 in f
    assert list(arguments.parse_frames("9-10,1,3-4")) == [1, 3, 4, 9, 10]
    assert repr(arguments.parse_frames("1,2,3,7")) == "1-3,7"
    for bad in ("5-1", "", "1,,2", "-3", "1-1048575", "99999999999999999999", "1048574", "x"):
        with pytest.raises(Exception) as info:
            arguments.parse_frames(bad)
        assert info.type.__name__ == "ArgumentTypeError", bad


def test_frame_file_is_complete_or_absent_when_the_disk_fills(tmp_path, monkeypatch):
    # Injected failure: the third os.write call says the disk is full.
    frame_files.write_frame(tmp_path, 1, b"x" * 1000)
    calls = {"n": 0}
    real_write = os.write

    def full_disk(fd, data):
        calls["n"] += 1
        if calls["n"] >= 3:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return real_write(fd, bytes(data[:100]))

    monkeypatch.setattr(frame_files.os, "write", full_disk)
    with pytest.raises(FrameError) as info:
        frame_files.write_frame(tmp_path, 3, b"y" * 1000)
    assert str(info.value).startswith("frame 3: could not write ")
    assert "No space left on device" in str(info.value)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["frame_0001.png"]   # no frame 3, no temp


def test_frame_file_replaces_a_link_instead_of_writing_through_it(tmp_path):
    outside = tmp_path / "outside.txt"
    outside.write_text("keep me")
    out = tmp_path / "out"
    out.mkdir()
    (out / "frame_0002.png").symlink_to(outside)
    frame_files.write_frame(out, 2, b"new")
    assert outside.read_text() == "keep me"
    assert not (out / "frame_0002.png").is_symlink() and (out / "frame_0002.png").read_bytes() == b"new"


def test_two_frame_files_for_one_frame_never_share_a_temporary_name(tmp_path):
    a, b = frame_files.FrameFile(tmp_path, 5), frame_files.FrameFile(tmp_path, 5)
    try:
        assert a.path != b.path and frame_files.TEMP_NAME.fullmatch(a.path.name) and frame_files.TEMP_NAME.fullmatch(b.path.name)
    finally:
        for f in (a, b):
            f.close()
            f.discard()


def test_stale_temporary_frames_of_dead_runs_are_removed_and_nothing_else(tmp_path):
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    live = os.getppid()
    names = {
        f".frame_0003.{frame_files.HOST}-{dead.pid}-abc_12.tmp": False,       # dead run on this host: removed
        f".frame_0004.{frame_files.HOST}-{live}-abc_12.tmp": True,            # a live process's write: kept
        f".frame_0005.otherhost-{dead.pid}-abc_12.tmp": True,        # another host: kept (young)
        f".frame_0006.otherhost-{dead.pid}-old.tmp": False,          # another host, over an hour old
        f".year.mp4.{frame_files.HOST}-{dead.pid}-k9_x.tmp": False,  # a killed run's movie: removed
        f".year.mp4.{frame_files.HOST}-{live}-k9_x.tmp": True,       # a movie being written: kept
        ".frame_0007.tmp.png": True, "notes.tmp": True, "frame_0008.png": True,
    }
    for name in names:
        (tmp_path / name).write_bytes(b"x")
    old = time.time() - 2 * frame_files.STALE_AGE_S
    os.utime(tmp_path / f".frame_0006.otherhost-{dead.pid}-old.tmp", (old, old))
    link = tmp_path / f".frame_0009.{frame_files.HOST}-{dead.pid}-lnk.tmp"
    link.symlink_to(tmp_path / "frame_0008.png")
    names[link.name] = True                                          # links are never touched
    assert frame_files.remove_stale_temps(tmp_path) == 3
    assert {p.name for p in tmp_path.iterdir()} == {n for n, keep in names.items() if keep}


def test_dither_is_blenders_triangle_noise_of_under_one_level():
    assert srgb.blender_dither(8, 4, 0.0) is None
    d4 = srgb.blender_dither(640, 360, 1.0)
    assert d4.shape == (360, 640, 4) and np.all(d4[..., 3] == 0)
    assert np.array_equal(d4[..., 0], d4[..., 2])                  # one value for R, G and B
    d = d4[..., 0]
    top = 0.0033 * 255
    assert d.shape == (360, 640) and np.abs(d).max() <= top
    assert abs(d.mean()) < 0.01 * top
    assert abs(np.mean(np.abs(d) < top / 2) - 0.75) < 0.01     # triangle pdf: P(|t| < 1/2) = 3/4
    assert np.array_equal(d, srgb.blender_dither(640, 360, 1.0)[..., 0])   # a fixed pattern per pixel
    assert np.allclose(srgb.blender_dither(640, 360, 0.5)[..., 0], d / 2)
    assert np.array_equal(srgb.blender_dither(640, 360, 1.0)[-1], srgb.blender_dither(640, 1, 1.0)[0])  # y from the bottom

