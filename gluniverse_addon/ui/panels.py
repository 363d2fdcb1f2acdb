"""The GL-Universe sidebar tab in the 3D viewport (N panel)."""
import bpy

from ..draw import viewport
from ..scene.state import BODY_ROLES
from . import ids


class _Panel:
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = ids.CATEGORY


class GLU_PT_main(_Panel, bpy.types.Panel):
    bl_idname = "GLU_PT_main"
    bl_label = "GL-Universe"

    def draw(self, context):
        s = context.scene.gl_universe_build
        col = self.layout.column(align=True)
        col.prop(s, "preset")
        if s.preset == "solar_system":
            row = col.row(align=True)
            row.prop(s, "date")
            row.operator(ids.DATE_NOW, text="", icon="TIME")
            col.prop(s, "days_per_frame")
            col.prop(s, "scale")
            col.prop(s, "orbit_curves")
            if s.scale == "true":
                col.prop(s, "focus")
        row = col.row(align=True)
        row.prop(s, "frame_start")
        row.prop(s, "frame_end")
        row = col.row(align=True)
        row.prop(s, "segments")
        row.prop(s, "rings")
        col.prop(s, "tolerance_px")
        col.prop(s, "textures")
        self.layout.operator(ids.BUILD_SCENE, icon="WORLD")
        row = self.layout.row(align=True)
        row.operator(ids.TOGGLE_SCENE, icon="FILE_REFRESH")
        row.operator_menu_enum(ids.FOCUS_BODY, "body", text="Focus", icon="VIEW_CAMERA")
        g = getattr(context.scene, "gl_universe", None)
        if g is not None and g.preset == "solar_system":
            self.layout.operator(ids.JUMP_TO_DATE, icon="NEXT_KEYFRAME")
        row = self.layout.row(align=True)
        row.operator(ids.FIND_ECLIPSE, text="Solar Eclipse", icon="LIGHT_SUN").kind = "solar"
        row.operator(ids.FIND_ECLIPSE, text="Lunar Eclipse", icon="SHADING_RENDERED").kind = "lunar"
        from ..core import precise
        if not precise.available():
            self.layout.label(text="Precise ephemeris (DE421) not installed: eclipses use the compact model (~20 km)",
                              icon="INFO")


class GLU_PT_lighting(_Panel, bpy.types.Panel):
    bl_idname = "GLU_PT_lighting"
    bl_label = "Lighting"
    bl_parent_id = "GLU_PT_main"

    @classmethod
    def poll(cls, context):
        return hasattr(context.scene, "gl_universe")

    def draw(self, context):
        g = context.scene.gl_universe
        col = self.layout.column()
        col.prop(g, "photometry", expand=True)
        if g.photometry == "physical":
            col.prop(g, "exposure")
            col.prop(g, "auto_exposure")
            col.label(text="Pixel = 2^EV \u00d7 I/F \u00d7 (1 AU / r)\u00b2", icon="INFO")
        col.prop(g, "shading_model", expand=True)
        col.prop(g, "global_ambient")
        col.prop(g, "light_ambient")
        col.prop(g, "light_color")
        att = col.column(align=True)
        att.label(text="Attenuation 1 / (kc + kl d + kq d\u00b2)")
        att.prop(g, "kc")
        att.prop(g, "kl")
        att.prop(g, "kq")
        ob = context.object
        if ob is not None and ob.gl_universe.role in BODY_ROLES:
            box = self.layout.box()
            box.label(text=f"Material: {ob.gl_universe.body}")
            for key in ("emissive", "ambient", "diffuse", "specular", "shininess"):
                box.prop(ob.gl_universe, key)
            box.operator(ids.RESET_MATERIAL, icon="LOOP_BACK")


class GLU_PT_viewport(_Panel, bpy.types.Panel):
    bl_idname = "GLU_PT_viewport"
    bl_label = "Viewport"
    bl_parent_id = "GLU_PT_main"

    def draw(self, context):
        on = viewport.is_enabled()
        self.layout.operator(ids.TOGGLE_VIEWPORT, text="Stop Drawing" if on else "Draw with GL-Universe",
                             icon="HIDE_OFF" if on else "HIDE_ON", depress=on)
        g = getattr(context.scene, "gl_universe", None)
        if g is not None:
            col = self.layout.column(heading="Show")
            col.prop(g, "show_orbits")
            col.prop(g, "show_labels")
            col.prop(g, "show_markers")
            col.prop(g, "show_rings")
            col.prop(g, "show_atmosphere")
            col.prop(g, "limb_darkening")
            col.prop(g, "sun_glare")
            col.prop(g, "show_hud")
            col = self.layout.column()
            col.prop(g, "star_brightness")
            col.prop(g, "limiting_magnitude")
            col.prop(g, "aa_samples")
        if viewport.last_error():
            self.layout.label(text=viewport.last_error(), icon="ERROR")
        self.layout.label(text="Fly: Shift+` (WASD, Q/E, Shift faster)", icon="INFO")


class GLU_PT_camera(_Panel, bpy.types.Panel):
    """The scene camera's projection: its own fields, the ones Cycles and GL_UNIVERSE both read."""
    bl_idname = "GLU_PT_camera"
    bl_label = "Camera"
    bl_parent_id = "GLU_PT_main"

    @classmethod
    def poll(cls, context):
        return context.scene.camera is not None and context.scene.camera.type == "CAMERA"

    def draw(self, context):
        cam = context.scene.camera.data
        col = self.layout.column()
        col.prop(cam, "type", text="Projection")
        if cam.type == "PANO":
            col.prop(cam, "panorama_type", text="Panorama")
            if cam.panorama_type.startswith("FISHEYE"):
                col.prop(cam, "fisheye_fov")
                if cam.panorama_type == "FISHEYE_EQUISOLID":
                    col.prop(cam, "fisheye_lens")
            elif cam.panorama_type == "EQUIRECTANGULAR":
                row = col.row(align=True)
                row.prop(cam, "latitude_min")
                row.prop(cam, "latitude_max")
                row = col.row(align=True)
                row.prop(cam, "longitude_min")
                row.prop(cam, "longitude_max")
            from ..core.panorama import KINDS
            if cam.panorama_type in KINDS:
                col.label(text="Renders and the viewport's camera view show the panorama", icon="INFO")
            else:
                col.label(text="GL-Universe draws fisheye, equirectangular and mirror ball panoramas only",
                          icon="ERROR")


class GLU_PT_render(_Panel, bpy.types.Panel):
    bl_idname = "GLU_PT_render"
    bl_label = "Render"
    bl_parent_id = "GLU_PT_main"

    def draw(self, context):
        self.layout.prop(context.scene.render, "filepath", text="Output")
        self.layout.operator(ids.RENDER_ANIMATION, icon="RENDER_ANIMATION")


CLASSES = (GLU_PT_main, GLU_PT_lighting, GLU_PT_viewport, GLU_PT_camera, GLU_PT_render)
register, unregister = bpy.utils.register_classes_factory(CLASSES)
