"""The architecture as tests: which layer may import which, and what loads when."""

import ast
import pathlib
import subprocess
import sys

import pytest

PACKAGE = pathlib.Path(__file__).resolve().parents[1] / "src" / "mifluid"


def imports_of(path):
    """The mifluid modules a source file imports (absolute names), function-level ones too."""
    module = ".".join(("mifluid",) + path.relative_to(PACKAGE).with_suffix("").parts)
    package = module.split(".") if path.name == "__init__.py" else module.split(".")[:-1]
    if path.name == "__init__.py":
        package = package[:-1]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and node.level:
            base = package[:len(package) - node.level + 1]
            found.add(".".join(base + ([node.module] if node.module else [])))
        elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith("mifluid"):
            found.add(node.module)
        elif isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.startswith("mifluid")}
    return found


def layer_files(layer):
    return sorted((PACKAGE / layer).rglob("*.py"))


@pytest.mark.parametrize("layer", ["analysis", "refine", "io", "scene"])
def test_lower_layers_never_import_the_engine(layer):
    offenders = {str(f.relative_to(PACKAGE)): sorted(m for m in imports_of(f)
                                                     if m.startswith("mifluid.engine")
                                                     or m.startswith("mifluid.apps")
                                                     or m.startswith("mifluid.study"))
                 for f in layer_files(layer)}
    assert not {f: m for f, m in offenders.items() if m}


@pytest.mark.parametrize("layer", ["io", "scene"])
def test_the_file_format_and_the_input_stand_alone(layer):
    """io and scene import only the package's root modules and themselves."""
    allowed = ("mifluid.constants", "mifluid.errors", "mifluid.geometry", "mifluid.memory",
               f"mifluid.{layer}")
    for f in layer_files(layer):
        outside = [m for m in imports_of(f) if m != "mifluid" and not m.startswith(allowed)]
        assert not outside, f"{f.relative_to(PACKAGE)} imports {outside}"


def test_root_modules_import_no_layer():
    for name in ("constants.py", "errors.py", "geometry.py", "jit.py", "memory.py"):
        assert not [m for m in imports_of(PACKAGE / name) if m != "mifluid.errors"], name


def loaded_after(statement):
    """The mifluid modules and whether numba is loaded after ``statement`` in a fresh Python."""
    code = (f"import sys; {statement}; "
            "print(sorted(m for m in sys.modules if m.startswith('mifluid'))); "
            "print('numba' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    modules, numba = out.stdout.strip().splitlines()
    return ast.literal_eval(modules), numba == "True"


def test_criteria_load_neither_the_engine_nor_numba():
    modules, numba = loaded_after("import mifluid.analysis.criteria, mifluid.analysis.viscosity, "
                                  "mifluid.refine.render, mifluid.io.trajectory")
    assert not [m for m in modules if m.startswith("mifluid.engine")]
    assert not numba


def test_import_mifluid_is_light_and_names_load_on_use():
    modules, numba = loaded_after("import mifluid")
    assert modules == ["mifluid"] and not numba
    modules, numba = loaded_after("from mifluid import Simulation, load_scene, SceneError, BlowUp, "
                                  "UnstableScene, write_netcdf, MifluidError")
    assert "mifluid.engine.simulation" in modules and numba


def test_no_import_cycles():
    """Tarjan's strongly connected components over the package's import graph."""
    modules = {}
    for f in PACKAGE.rglob("*.py"):
        name = ".".join(("mifluid",) + f.relative_to(PACKAGE).with_suffix("").parts)
        modules[name.removesuffix(".__init__")] = f
    graph = {}
    for name, f in modules.items():
        targets = set()
        for target in imports_of(f):
            while target and target not in modules:
                target = target.rpartition(".")[0]
            if target and target != name and not name.startswith(target + ".") \
                    and target != "mifluid":
                targets.add(target)
        graph[name] = targets
    index, low, stack, on_stack, cycles = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in graph[v]:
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
                cycles.append(sorted(component))

    for v in graph:
        if v not in index:
            visit(v)
    assert not cycles


@pytest.mark.parametrize("module", ["mifluid.analysis.criteria", "mifluid.scene", "mifluid.engine",
                                    "mifluid"])
def test_every_public_name_exists(module):
    import importlib
    package = importlib.import_module(module)
    assert [name for name in package.__all__ if not hasattr(package, name)] == []
