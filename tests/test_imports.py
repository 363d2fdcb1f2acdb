"""The package's imports, read from the source (every import statement, also those inside functions):
no circle anywhere, and each layer imports only the layers below it (core -> scene -> draw -> ui)."""
import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = "gluniverse_addon"
LAYERS = ("core", "scene", "draw", "ui")


def _modules():
    """{dotted name: (path, is_package)} of every module in the package."""
    out = {}
    for path in (ROOT / PACKAGE).rglob("*.py"):
        parts = list(path.relative_to(ROOT).with_suffix("").parts)
        is_package = parts[-1] == "__init__"
        out[".".join(parts[:-1] if is_package else parts)] = (path, is_package)
    return out


def import_graph():
    """{module: set of the package's modules it imports}; `from X import name` counts as importing the
    submodule X.name where there is one, else X."""
    modules = _modules()
    graph = {name: set() for name in modules}
    for name, (path, is_package) in modules.items():
        here = name.split(".") if is_package else name.split(".")[:-1]
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                graph[name].update(a.name for a in node.names if a.name in modules)
            elif isinstance(node, ast.ImportFrom):
                base = here[: len(here) - node.level + 1] if node.level else []
                target = ".".join(base + ([node.module] if node.module else []))
                for alias in node.names:
                    sub = f"{target}.{alias.name}"
                    if sub in modules:
                        graph[name].add(sub)
                    elif target in modules:
                        graph[name].add(target)
    return graph


def find_circle(graph):
    """One import circle as a list of modules (first == last), or None."""
    state = {}            # module -> "open" while on the current path, "done" once explored
    path = []

    def visit(module):
        state[module] = "open"
        path.append(module)
        for dep in sorted(graph[module]):
            if state.get(dep) == "open":
                return path[path.index(dep):] + [dep]
            if dep not in state:
                found = visit(dep)
                if found:
                    return found
        path.pop()
        state[module] = "done"
        return None

    for module in sorted(graph):
        if module not in state:
            found = visit(module)
            if found:
                return found
    return None


def test_the_circle_finder_sees_a_circle():
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}
    assert find_circle(graph) == ["a", "b", "c", "a"]
    assert find_circle({"a": {"b"}, "b": set()}) is None


def test_the_package_has_no_import_circle():
    graph = import_graph()
    assert f"{PACKAGE}.core.options" in graph and graph[f"{PACKAGE}.scene.build"], "the walk found the package"
    circle = find_circle(graph)
    assert circle is None, "import circle: " + " -> ".join(circle)


def test_each_layer_imports_only_the_layers_below():
    wrong = []
    for module, deps in import_graph().items():
        layer = module.split(".")[1] if "." in module else None
        for dep in deps:
            dep_layer = dep.split(".")[1] if "." in dep else None
            if layer in LAYERS and (dep_layer not in LAYERS or LAYERS.index(dep_layer) > LAYERS.index(layer)):
                wrong.append(f"{module} -> {dep}")
    assert not wrong, "imports against the layers: " + ", ".join(sorted(wrong))
