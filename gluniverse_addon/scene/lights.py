"""Lamps for Blender's own engines (EEVEE, Cycles): the GL_UNIVERSE engine ignores them."""
import bpy



def add_sun_lights(b, sun, bodies):
    """Light the built bodies for EEVEE and Cycles.

    b: the Builder (b.obj makes owned objects); sun: the Sun's object; bodies: {name: object}
    of the lit bodies (no Sun, no Stars).
    """
    light_data = b.own(bpy.data.lights.new("GL-Universe Sun light", "POINT"))
    light_data.energy = 1e4 if b.o["preset"] != "solar_system" else 1e6
    light_data.shadow_soft_size = 0.0
    b.obj("Sun Light", light_data, parent=sun, role="LIGHT", body="Sun")
