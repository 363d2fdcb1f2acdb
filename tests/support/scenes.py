"""One build shared by the tests that only read it (marked `shared_scene`: conftest does not reset
the file before them)."""

_shared = {}


def shared_scene(preset, **options):
    """The scene build_scene(preset, **options) made once, while it lives: a test that resets the file
    ends it, and the next reader builds it again on an empty file.  One shared scene at a time (a build
    of the same preset with other options would rebuild it)."""
    import bpy
    from gluniverse_addon.scene import build_scene
    key = (preset, tuple(sorted(options.items())))
    scene = _shared.get(key)
    try:
        if scene is not None and bpy.data.scenes.get(scene.name) == scene:
            return scene
    except ReferenceError:                  # removed by a reset since
        pass
    bpy.ops.wm.read_factory_settings(use_empty=True)
    _shared.clear()
    scene = _shared[key] = build_scene(preset, **options)
    return scene
