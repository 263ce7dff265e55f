"""The house keeps its shape (issue 19): docs/architecture.md names only modules that
exist and describes every package folder; imports go down the layers it gives; a
controller's name is spelled in its schema and its registry only; no function is longer
than 120 lines and no compiled function takes more than 12 arguments; and a new kind is
what the page says it is: a dummy environment built from its list of files runs."""

from __future__ import annotations

import ast
import importlib
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from auvpf.controllers import CONTROLLERS
from helpers import ROOT

PKG = ROOT / "auvpf"
DOC = (ROOT / "docs" / "architecture.md").read_text()


def _modules() -> dict[str, Path]:
    """Every module of the package by dotted name (packages by their own name)."""
    out = {}
    for f in PKG.rglob("*.py"):
        parts = f.relative_to(ROOT).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        out[name] = f
    return out


MODULES = _modules()
PACKAGES = sorted(n for n, f in MODULES.items() if f.name == "__init__.py" and n != "auvpf")


def _named_in_doc() -> set[str]:
    """The dotted names in backticks that start with a package or top-level module of auvpf."""
    tops = {n.split(".")[1] for n in MODULES if n != "auvpf"}
    names = set()
    for found in re.findall(r"`([a-z_][\w.]*)`", DOC):
        first = found.split(".")[0]
        if first in tops and "." in found or found in tops:
            names.add(found)
    return names


def test_every_module_the_page_names_exists():
    """`core.records.Problem`, `run.problem.build_problem`, `controllers.interface`...: the
    longest prefix that is a module exists, and the rest is an attribute of it."""
    missing = []
    for name in sorted(_named_in_doc()):
        parts = name.split(".")
        for k in range(len(parts), 0, -1):
            module = "auvpf." + ".".join(parts[:k])
            if module in MODULES:
                break
        else:
            missing.append(name)
            continue
        obj = importlib.import_module(module)
        for attr in parts[k:]:
            if not hasattr(obj, attr):
                missing.append(name)
                break
            obj = getattr(obj, attr)
    assert not missing, f"docs/architecture.md names what does not exist: {missing}"


def test_every_package_folder_and_module_is_described():
    """The layout block names every package folder; the table names every module of each."""
    layout = DOC[DOC.index("```\nauvpf/") : DOC.index("```", DOC.index("```\nauvpf/") + 3)]
    for pkg in PACKAGES:
        leaf = pkg.split(".")[-1]
        assert re.search(rf"^\s+{leaf}/\s", layout, re.M) or f"{leaf}/" in DOC, f"{pkg} is not described"
    table = DOC[DOC.index("| package | modules |") : DOC.index("## Layers")]
    for name in MODULES:
        parts = name.split(".")
        if len(parts) < 3 or MODULES[name].name == "__init__.py":
            continue  # top-level modules are in the layout block
        assert f"`{parts[-1]}`" in table, f"{name} is not in the table of modules"
    for name in MODULES:
        if len(name.split(".")) == 2 and MODULES[name].name != "__init__.py":
            assert f"{name.split('.')[1]}.py" in layout, f"{name} is not in the layout block"


# the layers of docs/architecture.md, lowest first: a module may import its own layer and below
LAYERS = [
    {"layout", "registry", "shipped", "folders", "paths"},
    {"config"},
    {"plants", "environment", "actuators", "controllers", "integrators.tableaus", "integrators", "sensing"},
    {"core"},
    {"integrators.fixed", "integrators.adaptive", "integrators.segments", "sensing.driver"},
    {"run"},
    {"report"},
    {"compare", "batch"},
    {"cli", "__main__", "auvpf", "api", "reference"},
]


def _layer(module: str) -> int:
    rel = module[len("auvpf.") :] if module.startswith("auvpf.") else "auvpf"
    best = None
    for i, group in enumerate(LAYERS):
        for g in group:
            if rel == g or rel.startswith(g + "."):
                if best is None or len(g) > best[1]:
                    best = (i, len(g))
    assert best is not None, f"{module} belongs to no layer of docs/architecture.md"
    return best[0]


def _imports(path: Path) -> set[str]:
    """The auvpf modules a file imports, at its top or inside functions."""
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.level == 0 and (node.module or "").startswith("auvpf"):
            base = node.module
            for a in node.names:
                out.add(f"{base}.{a.name}" if f"{base}.{a.name}" in MODULES else base)
        elif isinstance(node, ast.Import):
            out.update(a.name for a in node.names if a.name.startswith("auvpf"))
    return out


def test_imports_go_down_the_layers():
    up = []
    for name, path in MODULES.items():
        mine = _layer(name)
        for imported in _imports(path):
            if imported == "auvpf":
                continue
            if _layer(imported) > mine:
                up.append(f"{name} (layer {mine}) imports {imported} (layer {_layer(imported)})")
    assert not up, "imports that run up the layers:\n" + "\n".join(sorted(up))


def _strings(tree: ast.AST) -> list[str]:
    """The string constants of a module, docstrings left out."""
    docs = set()
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if isinstance(body, list) and body and isinstance(body[0], ast.Expr):
            if isinstance(body[0].value, ast.Constant) and isinstance(body[0].value.value, str):
                docs.add(id(body[0].value))
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Expr) and isinstance(node.value, ast.Constant) and isinstance(node.value.value, str):
            docs.add(id(node.value))  # attribute docstrings
    for node in ast.walk(tree):
        if isinstance(node, ast.Constant) and isinstance(node.value, str) and id(node) not in docs:
            out.append(node.value)
    return out


@pytest.mark.parametrize("name", list(CONTROLLERS))
def test_a_controller_name_is_spelled_in_its_schema_and_its_registry_only(name):
    spelled = sorted(
        m
        for m, path in MODULES.items()
        if any(re.search(rf"\b{name}\b", s) for s in _strings(ast.parse(path.read_text())))
    )
    assert set(spelled) <= {"auvpf.config.gains", "auvpf.controllers"}, f"{name!r} is spelled in {spelled}"


def test_functions_are_short_and_compiled_ones_take_few_arguments():
    long, wide = [], []
    for name, path in MODULES.items():
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.FunctionDef):
                lines = node.end_lineno - node.lineno + 1
                if lines > 120:
                    long.append(f"{name}.{node.name}: {lines} lines")
                compiled = any("njit" in ast.unparse(d) for d in node.decorator_list)
                n_args = len(node.args.args) + len(node.args.kwonlyargs)
                if compiled and n_args > 12:
                    wide.append(f"{name}.{node.name}: {n_args} arguments")
    assert not long and not wide, long + wide


def _doc_steps(title: str) -> list[str]:
    """The files that a "How to add" section of docs/architecture.md lists, in order."""
    start = DOC.index(f"### {title}")
    end = DOC.index("\n#", start + 4)
    return re.findall(r"^\d+\. `([^`]+)`", DOC[start:end], re.M)


_CALM = '''"""A test environment: no disturbance at all (tests/test_architecture.py)."""

from numba import njit


@njit(cache=True, error_model="numpy")
def calm(t, x, env, tau_e):
    """tau_E = 0 (N, N m)."""
    for i in range(6):
        tau_e[i] = 0.0
'''

_CHECK = """
import sys
import numpy as np
from auvpf.environment import ENVIRONMENTS, ENV_CALM
from auvpf.config import load_mission
from auvpf.run.problem import build_problem
from auvpf.core.closed_loop import evaluate
assert ENVIRONMENTS.names[-1] == "calm" and ENV_CALM == len(ENVIRONMENTS) - 1
m = load_mission(sys.argv[1])
prob = build_problem(m)
ev = evaluate(prob, 1.0, prob.x0)
assert np.any(ev.tau_e != 0.0), "the chapter's disturbance acts"
calm = evaluate(prob._replace(kinds=prob.kinds._replace(environment=ENV_CALM)), 1.0, prob.x0)
assert np.all(calm.tau_e == 0.0), calm.tau_e
assert np.array_equal(calm.dx[:6], ev.dx[:6]), "the kinematics do not see the disturbance"
assert not np.array_equal(calm.dx[6:12], ev.dx[6:12]), "the dynamics do"
print("calm ok")
"""


@pytest.mark.slow
def test_a_dummy_environment_from_the_documented_list_runs(tmp_path):
    """On a copy of the package, the steps of "How to add an environment" (a module, a
    registry entry, a branch in the closed loop) give a kind that the closed loop runs:
    with it the disturbance is zero where the chapter's acts."""
    steps = _doc_steps("How to add an environment")
    assert steps[:3] == ["auvpf/environment/<kind>.py", "auvpf/environment/__init__.py", "auvpf/core/closed_loop.py"]
    tree = tmp_path / "tree"
    shutil.copytree(PKG, tree / "auvpf", ignore=shutil.ignore_patterns("__pycache__"))
    (tree / "auvpf" / "environment" / "calm.py").write_text(_CALM)
    init = tree / "auvpf" / "environment" / "__init__.py"
    text = init.read_text()
    entry = '        Kind("calm", "no disturbance (a test)"),\n    ),\n)'
    assert text.count("    ),\n)") == 1, "the registry's table ends as the step expects"
    text = text.replace("    ),\n)", entry, 1) + '\nENV_CALM = ENVIRONMENTS.code("calm")\n'
    init.write_text(text)
    loop = tree / "auvpf" / "core" / "closed_loop.py"
    text = loop.read_text()
    anchor = "    sd = 0.0\n"
    assert text.count(anchor) == 1
    branch = "    elif kd.environment == ENV_CALM:\n        calm(t, x, model.env, tau_e)\n"
    text = text.replace(anchor, branch + anchor, 1)
    text = text.replace(
        "from auvpf.environment import ENV_CURRENT, ENV_SINUSOIDS",
        "from auvpf.environment import ENV_CALM, ENV_CURRENT, ENV_SINUSOIDS\nfrom auvpf.environment.calm import calm",
    )
    loop.write_text(text)
    res = subprocess.run([sys.executable, "-c", _CHECK, str(ROOT / "missions" / "helix.yaml")], capture_output=True,
                         text=True, cwd=tmp_path, env={"PYTHONPATH": str(tree), "PATH": "",
                                                       "NUMBA_CACHE_DIR": str(tmp_path / "cache")})  # fmt: skip
    assert res.returncode == 0 and res.stdout == "calm ok\n", res.stderr[-3000:]
