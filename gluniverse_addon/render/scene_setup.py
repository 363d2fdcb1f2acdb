"""Build the scene a command-line run renders and set its engine, size, colour and sky flags.

The camera is aimed afterwards by the caller (scripts/render.py's aim_camera).
"""
import sys

from .errors import UsageError

ENGINES = {"gl": "GL_UNIVERSE", "eevee": None, "cycles": "CYCLES", "workbench": "BLENDER_WORKBENCH"}
SKY_FLAGS = (("orbits", "show_orbits"), ("labels", "show_labels"), ("markers", "show_markers"),
             ("samples", "aa_samples"), ("star_brightness", "star_brightness"),
             ("limiting_magnitude", "limiting_magnitude"), ("exposure", "exposure"), ("auto_exposure", "auto_exposure"))
WORKBENCH_AA = [("OFF", 1), ("FXAA", 1), ("5", 5), ("8", 8), ("11", 11), ("16", 16), ("32", 32)]


def engine_id(bpy, name):
    if name != "eevee":
        return ENGINES[name]
    items = bpy.types.RenderSettings.bl_rna.properties["engine"].enum_items.keys()
    return "BLENDER_EEVEE_NEXT" if "BLENDER_EEVEE_NEXT" in items else "BLENDER_EEVEE"


def apply_sky_flags(scene, args):
    """--orbits ... --limiting-magnitude onto scene.gl_universe where the add-on has the field."""
    glu = scene.gl_universe
    for flag, attr in SKY_FLAGS:
        value = getattr(args, flag)
        if value is None or value is False:
            continue
        if hasattr(glu, attr):
            setattr(glu, attr, value)
        else:
            print(f"render.py: --{flag.replace('_', '-')}: this GL-Universe has no scene.gl_universe.{attr} "
                  "yet; ignored", file=sys.stderr)


def engine_samples(scene, engine, samples):
    if samples is None:
        if engine == "cycles":
            scene.cycles.samples = 16
        elif engine == "eevee":
            scene.eevee.taa_render_samples = 4
        return
    if engine == "cycles":
        scene.cycles.samples = samples
    elif engine == "eevee":
        scene.eevee.taa_render_samples = samples
    elif engine == "workbench":
        steps = WORKBENCH_AA
        scene.display.render_aa = next((k for k, n in steps[1:] if n >= samples), "32") if samples > 1 else "OFF"


def build_options(args):
    """build_scene's keyword arguments from the flags."""
    frames = args.frames
    options = {"textures": not args.no_textures, "epoch_frame": args.date_frame,
               "frame_start": frames.first, "frame_end": max(frames.last, frames.first + 1)}
    for key, value in (("date", args.date), ("scale", args.scale), ("days_per_frame", args.days_per_frame),
                       ("fps", args.fps)):
        if value is not None:
            options[key] = value
    if args.orbits and args.engine != "gl" and args.preset == "solar_system":
        options["orbit_curves"] = True           # Blender's engines see the orbits as curve objects
    return options


def set_image_output(scene, float_frames):
    """What save_render writes: 8-bit RGBA PNG through the Standard view, or (float_frames: the
    pixels are read back for the HUD, EXR frames or the movie) linear 32-bit RGBA EXR."""
    im = scene.render.image_settings
    if float_frames:
        im.file_format, im.color_mode, im.color_depth, im.exr_codec = "OPEN_EXR", "RGBA", "32", "ZIP"
    else:
        im.file_format, im.color_mode, im.color_depth = "PNG", "RGBA", "8"


def setup_scene(bpy, args):
    """Build the scene and set everything the frames need; UsageError for builder refusals."""
    from ..scene import build_scene
    try:
        scene = build_scene(args.preset, **build_options(args))
    except ValueError as exc:
        raise UsageError(str(exc).splitlines()[0] if str(exc) else "build_scene refused the options") from None
    scene.gl_universe.shading_model = args.shading
    apply_sky_flags(scene, args)
    r = scene.render
    r.engine = engine_id(bpy, args.engine)
    r.resolution_x, r.resolution_y = args.resolution
    r.resolution_percentage = 100
    set_image_output(scene, needs_pixels(args))
    vs = scene.view_settings
    vs.view_transform, vs.look, vs.exposure, vs.gamma, vs.use_curve_mapping = "Standard", "None", 0.0, 1.0, False
    scene.display_settings.display_device = "sRGB"
    engine_samples(scene, args.engine, args.samples)
    window = bpy.context.window
    if window is not None:
        window.scene = scene
    return scene


def needs_pixels(args):
    """True when a Blender engine's frames must come back as linear pixels (not a PNG saved by Blender)."""
    return args.engine != "gl" and (args.format != "png" or args.hud is not None or args.video is not None)
