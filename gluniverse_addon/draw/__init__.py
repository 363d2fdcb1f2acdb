"""Drawing with Blender's gpu module: shaders, batches and the one draw routine."""
