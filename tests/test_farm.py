"""A saved .blend rendered by a farm in chunks (blender -b file.blend -s S -e E -a) gives the frames of
one whole run: the GL_UNIVERSE engine reads only the file and the frame."""
import numpy as np
import pytest

pytestmark = pytest.mark.gpu


@pytest.mark.parametrize("preset, options", [("heliocentric", {}), ("solar_system", {}),
                                             ("solar_system", {"scale": "true", "focus": "Earth"})])
def test_chunks_of_a_saved_file_equal_the_whole_run(gpu_ready, tmp_path, preset, options):
    import bpy
    from PIL import Image
    from gluniverse_addon import registration
    from gluniverse_addon.scene import build_scene
    registration.register()
    try:
        scene = build_scene(preset, textures=True, frame_end=10, **options)
        scene.render.engine = "GL_UNIVERSE"
        scene.render.resolution_x, scene.render.resolution_y = 96, 54
        scene.render.image_settings.file_format = "PNG"
        blend = tmp_path / "shot.blend"
        bpy.ops.wm.save_as_mainfile(filepath=str(blend))

        def render(start, end, out):
            bpy.ops.wm.open_mainfile(filepath=str(blend))
            shot = next(s for s in bpy.data.scenes if s.gl_universe.preset == preset)
            shot.frame_start, shot.frame_end = start, end            # what -s S -e E does
            shot.render.filepath = str(tmp_path / out / "frame_")
            bpy.context.window.scene = shot
            bpy.ops.render.render(animation=True, scene=shot.name)
            return {f: np.asarray(Image.open(tmp_path / out / f"frame_{f:04d}.png")) for f in range(start, end + 1)}
        whole = render(1, 4, "whole")
        chunk = render(3, 4, "chunk")
        for f in (3, 4):
            assert np.array_equal(chunk[f], whole[f]), f
        assert not np.array_equal(whole[1], whole[4])                  # the bodies moved
    finally:
        bpy.ops.wm.read_factory_settings(use_empty=True)
        registration.unregister()


def _output(scene, media, file_format, path):
    im = scene.render.image_settings
    if hasattr(im, "media_type"):                                     # Blender 5: image, multilayer or video
        im.media_type = media
    im.file_format = file_format
    scene.render.filepath = str(path)


def test_the_addons_own_render_writes_through_blenders_output_settings(gpu_ready, tmp_path):
    """F12 (a still), Ctrl+F12 and `blender -b shot.blend -a` with GL_UNIVERSE as the engine write what the
    scene's output settings ask for: PNG frames, an FFmpeg H.264 movie of those frames (PyAV decodes it
    within 32 dB of the PNGs) and multilayer EXR frames in linear light (the PNGs within 2 levels)."""
    import av
    import bpy
    from PIL import Image
    from gluniverse_addon import registration
    from gluniverse_addon.render import exr, srgb
    from gluniverse_addon.scene import build_scene
    registration.register()
    try:
        scene = build_scene("solar_system", textures=True, frame_end=3)
        scene.render.engine = "GL_UNIVERSE"
        scene.render.resolution_x, scene.render.resolution_y = 96, 54
        scene.frame_start, scene.frame_end = 1, 3
        bpy.context.window.scene = scene
        layer = scene.view_layers[0].name
        _output(scene, "IMAGE", "PNG", tmp_path / "png" / "frame_")
        bpy.ops.render.render(animation=True, scene=scene.name)                       # Ctrl+F12
        pngs = [np.asarray(Image.open(tmp_path / "png" / f"frame_000{f}.png").convert("RGB")).astype(float)
                for f in (1, 2, 3)]
        scene.frame_set(2)
        _output(scene, "IMAGE", "PNG", tmp_path / "still.png")
        bpy.ops.render.render(write_still=True, scene=scene.name)                      # F12
        assert np.array_equal(np.asarray(Image.open(tmp_path / "still.png").convert("RGB")), pngs[1])
        _output(scene, "MULTI_LAYER_IMAGE", "OPEN_EXR_MULTILAYER", tmp_path / "exr" / "frame_")
        bpy.ops.render.render(animation=True, scene=scene.name)
        dither = srgb.blender_dither(96, 54, scene.render.dither_intensity)
        for f in (1, 2, 3):
            linear = exr.decode_exr(tmp_path / "exr" / f"frame_000{f}.exr", layer=f"{layer}.Combined.")
            mine = srgb.linear_to_srgb8(linear, dither)[..., :3].astype(float)
            assert pngs[f - 1].max() > 200 and np.abs(mine - pngs[f - 1]).max() <= 2, f
        _output(scene, "VIDEO", "FFMPEG", tmp_path / "movie_")
        scene.render.ffmpeg.format, scene.render.ffmpeg.codec = "MPEG4", "H264"
        scene.render.ffmpeg.constant_rate_factor = "PERC_LOSSLESS"
        blend = tmp_path / "shot.blend"
        bpy.ops.wm.save_as_mainfile(filepath=str(blend))
        bpy.ops.wm.open_mainfile(filepath=str(blend))                                 # blender -b shot.blend -a
        shot = next(s for s in bpy.data.scenes if s.gl_universe.preset == "solar_system")
        bpy.context.window.scene = shot
        bpy.ops.render.render(animation=True, scene=shot.name)
        with av.open(str(tmp_path / "movie_0001-0003.mp4")) as c:
            assert c.streams.video[0].codec_context.name == "h264"
            movie = [fr.to_ndarray(format="rgb24").astype(float) for fr in c.decode(video=0)]
        assert len(movie) == 3
        for png, decoded in zip(pngs, movie):
            assert 10 * np.log10(255.0 ** 2 / np.mean((png - decoded) ** 2)) >= 32.0
    finally:
        bpy.ops.wm.read_factory_settings(use_empty=True)
        registration.unregister()
