"""The package's structure: its own imports form no loop, counting those made inside functions too (a loop hidden
behind a function-level import is still a loop: neither module can be read, tested or moved without the other)."""

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "squeal_delay"


def module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def own_imports(path: Path, modules: set[str], name: str | None = None) -> set[str]:
    """The package modules ``path`` imports, anywhere in the file (``from squeal_delay.x import y`` counts x.y
    where x.y is a module, else x; relative imports are resolved)."""
    name = module_name(path) if name is None else name
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join([*anchor, base] if base else anchor)
            targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in modules else base for a in node.names]
        else:
            continue
        for t in targets:
            while t and t not in modules:  # squeal_delay.x.y where only squeal_delay.x is a module
                t = t.rpartition(".")[0]
            if t and t != name:
                found.add(t)
    return found


def import_graph() -> dict[str, set[str]]:
    paths = sorted(PACKAGE.rglob("*.py"))
    modules = {module_name(p) for p in paths}
    return {module_name(p): own_imports(p, modules) for p in paths}


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan's algorithm)."""
    index, low, stack, on_stack, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                out.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_the_cycle_finder_finds_a_planted_loop():
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}, "e": set()}
    assert cycles(graph) == [["a", "b", "c"]]
    assert cycles({"a": {"b"}, "b": set()}) == []


def test_the_graph_sees_imports_inside_functions(tmp_path):
    source = tmp_path / "m.py"
    source.write_text("def f():\n    from squeal_delay.io import write_json\n    import squeal_delay.model.mode\n")
    assert own_imports(source, {"squeal_delay.io", "squeal_delay.model.mode", "m"}, name="m") == {
        "squeal_delay.io",
        "squeal_delay.model.mode",
    }


def test_the_package_has_no_import_loop():
    graph = import_graph()
    assert len(graph) > 20  # the walk found the package
    assert cycles(graph) == []


#: The modules every subpackage may import (they import no subpackage but ``model``, through the package's
#: ``__init__``), and what each subpackage may import besides itself (docs/architecture.md, "The package").
BASE = {"squeal_delay", "errors", "io", "progress", "sheets", "schemas", "_lazy", "yamlfile"}
SCIENCE = {"model", "stability", "signals", "simulation", "orbits", "campaign"}
ALLOWED = {
    "model": set(),
    "stability": {"model"},
    "signals": set(),
    "simulation": {"model", "stability", "signals"},
    "orbits": {"model", "stability", "simulation"},
    "campaign": {"stability", "signals"},
    "pipeline": SCIENCE,
    "plotting": set(),  # views draw what rules computed (tests/plotting/test_plotting.py)
    "cli": SCIENCE | {"pipeline", "plotting"},
}


def part(module: str) -> str:
    """The subpackage (or base module) a module belongs to: ``squeal_delay.orbits.bands`` -> ``orbits``."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "squeal_delay"


def test_each_subpackage_imports_only_what_it_may():
    wrong = []
    for module, targets in import_graph().items():
        here = part(module)
        if here in BASE:
            allowed = BASE  # the base imports no science (but the package's __init__ its one name)
            allowed = allowed | ({"model"} if module == "squeal_delay" else set())
        else:
            allowed = BASE | ALLOWED[here] | {here}
        wrong += [f"{module} -> {t}" for t in sorted(targets) if part(t) not in allowed]
    assert wrong == []


def test_every_module_belongs_to_a_known_part():
    assert {part(m) for m in import_graph()} <= BASE | set(ALLOWED)


def test_no_module_is_over_600_lines():
    long = {
        p.relative_to(PACKAGE).as_posix(): n
        for p in PACKAGE.rglob("*.py")
        if (n := len(p.read_text(encoding="utf-8").splitlines())) > 600
    }
    assert long == {}


#: Third-party libraries whose import is worth deferring (each costs 0.1-0.5 s of a job's or a command's start).
HEAVY = {"numba", "llvmlite", "scipy", "matplotlib", "jsonschema", "pandas", "pyarrow"}
#: Modules that defer the stages they use: a command loads only what its subcommand needs, and a job that
#: unpickles its specs only the stages those specs hold (the start-up each saves is in docs/architecture.md);
#: the package itself defers its mode (and NumPy), so that a rule script hands its job to a warm worker without it.
DEFERRING = {"squeal_delay", "squeal_delay.pipeline.specs", "squeal_delay.pipeline.config"}


def top_level_imports(path: Path, modules: set[str]) -> set[str]:
    out = set()
    for node in ast.parse(path.read_text(encoding="utf-8")).body:
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
            out.add(node.module)
    return out


def loads_heavy(module: str, paths: dict[str, Path], seen: set[str]) -> bool:
    """Whether importing ``module`` imports a :data:`HEAVY` library, through its packages and its top-level
    imports."""
    parts = module.split(".")
    for name in (".".join(parts[:i]) for i in range(1, len(parts) + 1)):
        if name in seen or name not in paths:
            continue
        seen.add(name)
        for imported in top_level_imports(paths[name], set(paths)):
            if imported.split(".")[0] in HEAVY:
                return True
            if imported.startswith("squeal_delay") and loads_heavy(imported, paths, seen):
                return True
    return False


def test_the_packages_own_imports_sit_at_the_top_unless_they_defer_a_heavy_library():
    paths = {module_name(p): p for p in PACKAGE.rglob("*.py")}
    lazy = []
    for module, path in sorted(paths.items()):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        top = {id(n) for n in tree.body} | {id(x) for n in tree.body if isinstance(n, ast.If) for x in ast.walk(n)}
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and id(node) not in top and (node.module or "").startswith("squeal"):
                if module.startswith("squeal_delay.cli.") or module in DEFERRING:
                    continue
                if not loads_heavy(node.module, paths, set()):
                    lazy.append(f"{module}:{node.lineno} {node.module}")
    assert lazy == []
