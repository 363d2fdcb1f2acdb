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
