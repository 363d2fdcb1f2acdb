"""Constants shared across GL-Universe, defined once."""
import math

J2000 = 2451545.0                              # JD (TDB) of 2000-01-01 12:00 TT
AU_KM = 149_597_870.7                          # IAU 2012 Resolution B2
OBLIQUITY_J2000 = math.radians(84381.448 / 3600.0)   # IAU 1976, the J2000 ecliptic's tilt
SECONDS_PER_DAY = 86400.0
PRESETS = ("geocentric", "heliocentric", "solar_system")
CLASSIC_PRESETS = ("heliocentric", "geocentric")
SCALES = ("classic", "compressed", "true")
MATERIAL_COLOURS = ("emissive", "ambient", "diffuse", "specular")
MATERIAL_KEYS = MATERIAL_COLOURS + ("shininess",)
MAX_FRAME = 1_048_574                          # Blender's last frame
