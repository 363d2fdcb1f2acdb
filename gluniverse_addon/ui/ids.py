"""Every bl_idname of the add-on, defined once."""
BUILD_SCENE = "glu.build_scene"
TOGGLE_SCENE = "glu.toggle_scene"
FOCUS_BODY = "glu.focus_body"
JUMP_TO_DATE = "glu.jump_to_date"
FIND_ECLIPSE = "glu.find_eclipse"
DATE_NOW = "glu.date_now"
RESET_MATERIAL = "glu.reset_material"
TOGGLE_VIEWPORT = "glu.toggle_viewport"
RENDER_ANIMATION = "glu.render_animation"
CATEGORY = "GL-Universe"
TOGGLE_SCENE_KEY = "F5"      # unused in Blender's default keymap (checked by the tests)


def addon_package():
    """The add-on's top package: 'gluniverse_addon' in a checkout, 'bl_ext.<repo>.gl_universe' installed."""
    return __package__.rsplit(".", 1)[0]
