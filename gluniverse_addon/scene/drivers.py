"""Simple-Expression drivers (no Python, so no Auto Run needed) for lamps and node materials."""


def add_driver(idblock, path, expression, variables, index=-1):
    """Add a driver on idblock.path (array element `index`) computing `expression`.

    variables: {name: spec}, spec one of
      ("LOC_DIFF", a, b)         world distance between objects a and b
      ("LOC", ob, axis)          world location of ob along axis 0, 1, 2
      ("SCENE", scene, path)     a scene property, e.g. "gl_universe.kc"
      ("OBJECT", ob, path)       an object property, e.g. "gl_universe.radii[0]"
    """
    fcurve = idblock.driver_add(path, index) if index >= 0 else idblock.driver_add(path)
    drv = fcurve.driver
    drv.type = "SCRIPTED"
    for name, spec in variables.items():
        var = drv.variables.new()
        var.name = name
        kind, target = spec[0], var.targets[0]
        if kind == "LOC_DIFF":
            var.type = "LOC_DIFF"
            target.id, var.targets[1].id = spec[1], spec[2]
        elif kind == "LOC":
            var.type = "TRANSFORMS"
            target.id = spec[1]
            target.transform_type = "LOC_" + "XYZ"[spec[2]]
            target.transform_space = "WORLD_SPACE"
        elif kind in ("SCENE", "OBJECT"):
            var.type = "SINGLE_PROP"
            target.id_type = kind
            target.id = spec[1]
            target.data_path = spec[2]
        else:
            raise ValueError(f"variables[{name!r}]: unknown kind {kind!r}")
    drv.expression = expression
    return fcurve


def node_value(node, socket=0, output=True):
    """Data path of a node socket's default value inside its node tree."""
    side = "outputs" if output else "inputs"
    return f'nodes["{node}"].{side}[{socket}].default_value'
