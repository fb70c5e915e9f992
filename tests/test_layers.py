"""The layer rules, checked on the source of every module under src/clearnav.

Dependencies point one way. Each subpackage sits on a floor; a module may import
its own package, the packages on lower floors and the leaf modules, never a
package on its own floor or above:

  floor 0  clearnav.grid                        the world: occupancy and clearance
  floor 1  clearnav.maps, .planning, .robot,    each reads grids; none needs another
           .messages                            (messages: ROS messages of grids, poses, paths)
  floor 2  clearnav.control                     follows a path, reading the robot's state
  floor 3  clearnav.sim                         moves the robot under a controller
  floor 4  clearnav.bench, .ros_interface      benchmarks; the ROS nodes' interface as data
  floor 5  clearnav.batch                       planning on a Dask cluster (the benches' queries too)
  floor 6  clearnav.viz, .record, .ros          outputs: figures, bags, ROS nodes
  floor 7  clearnav (the package's __init__)    the curated API: nothing below imports it
  floor 8  clearnav.cli                         the command
  floor 9  clearnav.web                         the browser workbench: it answers requests
                                                with the commands' own code (plan_from_args,
                                                outcome_json), so its JSON is theirs

One import climbs, and only it: ``clearnav serve`` (clearnav.cli.serve) starts the
web app, inside its ``run()`` so that importing the command line never loads it
(:data:`LAUNCHERS`).

Leaf modules (``clearnav.errors``, ``clearnav.params`` and every ``clearnav._*``
module) may be imported from anywhere and import only other leaf modules.

Third-party packages: numba only in kernel modules (``*_kernels.py``), matplotlib
only in clearnav.viz and never ``matplotlib.pyplot`` (figures are drawn on their
own Agg canvas), rclpy only in clearnav.ros.

Every import counts: module level, inside functions, under ``TYPE_CHECKING``,
relative, and ``importlib.import_module("...")`` with a literal name.
"""

from __future__ import annotations

import ast
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src"
ROOT = "clearnav"

FLOORS: tuple[frozenset[str], ...] = (
    frozenset({"clearnav.grid"}),
    frozenset({"clearnav.maps", "clearnav.planning", "clearnav.robot", "clearnav.messages"}),
    frozenset({"clearnav.control"}),
    frozenset({"clearnav.sim"}),
    frozenset({"clearnav.bench", "clearnav.ros_interface"}),
    frozenset({"clearnav.batch"}),
    frozenset({"clearnav.viz", "clearnav.record", "clearnav.ros"}),
    frozenset({"clearnav"}),
    frozenset({"clearnav.cli"}),
    frozenset({"clearnav.web"}),
)
# (importing module, imported unit): the launchers allowed to import a floor above.
LAUNCHERS = frozenset({("clearnav.cli.serve", "clearnav.web")})
FLOOR = {unit: k for k, units in enumerate(FLOORS) for unit in units}
NAMED_LEAVES = frozenset({"clearnav.errors", "clearnav.params"})
LEAF = "leaf"

KERNEL_SUFFIX = "_kernels"
THIRD_PARTY_RULES = (
    # (imported package, where it may be imported, the rule as the failure states it)
    ("numba", "kernel", "numba may be imported only by kernel modules (*_kernels.py)"),
    ("matplotlib.pyplot", "nowhere", "no pyplot: figures are drawn on their own Agg canvas"),
    ("matplotlib", "clearnav.viz", "matplotlib may be imported only inside clearnav.viz"),
    ("rclpy", "clearnav.ros", "rclpy may be imported only inside clearnav.ros"),
)


@dataclass(frozen=True)
class Violation:
    importer: str
    imported: str
    rule: str
    line: int

    def __str__(self) -> str:
        return f"{self.importer} imports {self.imported} (line {self.line}): {self.rule}"


def module_names(src: Path) -> dict[str, Path]:
    """Dotted name -> file of every module under ``src/clearnav`` (packages by __init__)."""
    names = {}
    for path in sorted((src / ROOT).rglob("*.py")):
        parts = path.relative_to(src).with_suffix("").parts
        if parts[-1] == "__init__":
            parts = parts[:-1]
        names[".".join(parts)] = path
    return names


def _imports(
    tree: ast.AST, module: str, is_package: bool, known: set[str]
) -> Iterator[tuple[str, int]]:
    """(imported module, line) for every import in ``tree``, wherever it is."""
    package = module if is_package else module.rpartition(".")[0]
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield alias.name, node.lineno
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                source = ".".join([*base, node.module] if node.module else base)
            else:
                source = node.module or ""
            ours = source == ROOT or source.startswith(f"{ROOT}.")
            for alias in node.names:
                # `from clearnav import _validate` imports the module clearnav._validate;
                # `from matplotlib import pyplot` is matplotlib.pyplot, whatever pyplot is.
                candidate = f"{source}.{alias.name}"
                yield (candidate if candidate in known or not ours else source), node.lineno
        elif (
            isinstance(node, ast.Call)
            and (
                (isinstance(node.func, ast.Attribute) and node.func.attr == "import_module")
                or (
                    isinstance(node.func, ast.Name)
                    and node.func.id in {"import_module", "__import__"}
                )
            )
            and node.args
            and isinstance(node.args[0], ast.Constant)
            and isinstance(node.args[0].value, str)
        ):
            yield node.args[0].value, node.lineno


def unit_of(module: str, subpackages: set[str]) -> str:
    """The layer unit of a clearnav module: its subpackage, the facade, or the leaf set."""
    if module == ROOT:
        return ROOT
    top = ".".join(module.split(".")[:2])
    if top in subpackages:
        return top
    if top in NAMED_LEAVES or top.startswith(f"{ROOT}._"):
        return LEAF
    return top  # a top-level module that is neither a leaf nor a package: not in the table


def _floor_name(unit: str) -> str:
    return f"{unit} (floor {FLOOR[unit]})" if unit in FLOOR else f"{unit} (not in the layer table)"


def _layer_rule(importer_unit: str, target_unit: str) -> str | None:
    """Why ``importer_unit`` may not import ``target_unit``, or None when it may."""
    if target_unit == importer_unit:
        return None
    if importer_unit == LEAF:
        return "a leaf module (clearnav.errors, clearnav.params, clearnav._*) imports only leaf modules"
    if target_unit == LEAF:
        return None
    if importer_unit not in FLOOR or target_unit not in FLOOR:
        missing = importer_unit if importer_unit not in FLOOR else target_unit
        return f"{missing} is not in the layer table of tests/test_layers.py: give it a floor"
    if FLOOR[target_unit] < FLOOR[importer_unit]:
        return None
    where = "the same floor" if FLOOR[target_unit] == FLOOR[importer_unit] else "a higher floor"
    return (
        f"dependencies point one way: {_floor_name(importer_unit)} may not import "
        f"{_floor_name(target_unit)}, which is on {where}"
    )


def _third_party_rule(importer: str, path: Path, imported: str) -> str | None:
    for package, allowed, rule in THIRD_PARTY_RULES:
        if imported != package and not imported.startswith(f"{package}."):
            continue
        if allowed == "kernel":
            ok = path.stem.endswith(KERNEL_SUFFIX)
        elif allowed == "nowhere":
            ok = False
        else:
            ok = importer == allowed or importer.startswith(f"{allowed}.")
        return None if ok else rule
    return None


def check(src: Path) -> list[Violation]:
    """Every broken layer rule in the tree ``src/clearnav``."""
    modules = module_names(src)
    known = set(modules)
    subpackages = {
        name
        for name, path in modules.items()
        if path.name == "__init__.py" and name.count(".") == 1
    }
    found = []
    for importer, path in modules.items():
        tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
        importer_unit = unit_of(importer, subpackages)
        for imported, line in _imports(tree, importer, path.name == "__init__.py", known):
            if imported == ROOT or imported.startswith(f"{ROOT}."):
                target = unit_of(imported, subpackages)
                launcher = (importer, target) in LAUNCHERS
                rule = None if launcher else _layer_rule(importer_unit, target)
            else:
                rule = _third_party_rule(importer, path, imported)
            if rule is not None:
                found.append(Violation(importer, imported, rule, line))
    return found


def test_the_layer_rules_hold() -> None:
    violations = check(SRC)
    assert not violations, "layer rules broken:\n" + "\n".join(map(str, violations))


def test_every_subpackage_has_a_floor() -> None:
    packages = {p.parent.name for p in (SRC / ROOT).glob("*/__init__.py")}
    assert {f"{ROOT}.{name}" for name in packages} <= set(FLOOR)


def _write(root: Path, files: dict[str, str]) -> None:
    for name, text in files.items():
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")


def test_the_checker_catches_synthetic_violations(tmp_path: Path) -> None:
    _write(
        tmp_path,
        {
            "clearnav/__init__.py": "from clearnav.grid import thing\n",
            "clearnav/errors.py": "",
            "clearnav/_leafy.py": "from clearnav import errors\nimport clearnav.grid.cells\n",
            "clearnav/stray.py": "",
            "clearnav/grid/__init__.py": "from clearnav import _leafy\n",
            "clearnav/grid/cells.py": "def f():\n    from clearnav.sim import run\n",
            "clearnav/grid/_kernels.py": "import numba\n",
            "clearnav/grid/slow.py": "from numba import njit\n",
            "clearnav/maps/__init__.py": "from clearnav.planning import search\n",
            "clearnav/planning/__init__.py": "",
            "clearnav/planning/search.py": "from ..control import base\nimport clearnav\n",
            "clearnav/control/__init__.py": "",
            "clearnav/control/base.py": "import matplotlib.pyplot as plt\n",
            "clearnav/sim/__init__.py": "",
            "clearnav/sim/run.py": (
                "from typing import TYPE_CHECKING\n"
                "if TYPE_CHECKING:\n    import rclpy\n"
                "import importlib\nimportlib.import_module('clearnav.cli')\n"
            ),
            "clearnav/viz/__init__.py": "from matplotlib.figure import Figure\n",
            "clearnav/viz/plots.py": "from matplotlib import pyplot\n",
            "clearnav/weird/__init__.py": "",
            "clearnav/cli/__init__.py": "import clearnav.weird\nimport clearnav.stray\n",
        },
    )
    got = {(v.importer, v.imported, v.line) for v in check(tmp_path)}
    assert got == {
        ("clearnav._leafy", "clearnav.grid.cells", 2),  # a leaf imports a subpackage
        ("clearnav.grid.cells", "clearnav.sim.run", 2),  # a lazy import climbing up
        ("clearnav.grid.slow", "numba.njit", 1),  # numba outside a kernel module
        ("clearnav.maps", "clearnav.planning.search", 1),  # the same floor
        ("clearnav.planning.search", "clearnav.control.base", 1),  # relative, climbing up
        ("clearnav.planning.search", "clearnav", 2),  # the facade, from inside
        ("clearnav.control.base", "matplotlib.pyplot", 1),  # pyplot, outside viz at that
        ("clearnav.viz.plots", "matplotlib.pyplot", 1),  # pyplot, even inside viz
        ("clearnav.sim.run", "rclpy", 3),  # rclpy outside ros, even for type checking
        ("clearnav.sim.run", "clearnav.cli", 5),  # import_module("...") counts
        ("clearnav.cli", "clearnav.weird", 1),  # a package without a floor
        ("clearnav.cli", "clearnav.stray", 2),  # a top-level module that is not a leaf
    }
    messages = {str(v) for v in check(tmp_path)}
    assert (
        "clearnav.maps imports clearnav.planning.search (line 1): dependencies point one way: "
        "clearnav.maps (floor 1) may not import clearnav.planning (floor 1), which is on the "
        "same floor"
    ) in messages
    assert (
        "clearnav.grid.slow imports numba.njit (line 1): numba may be imported only by kernel "
        "modules (*_kernels.py)"
    ) in messages
