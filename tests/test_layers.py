"""The package's map: its subpackages are layers, and no module imports from a layer above
its own (docs/architecture.md draws them); every module is on the map."""
import ast
import pathlib
import re

import crw_sym

PACKAGE = pathlib.Path(crw_sym.__file__).parent
ROOT = PACKAGE.parents[1]

#: The layers, lowest first. Subpackages of one layer do not import each other.
LAYERS = (("util",), ("core",), ("io",), ("gait",), ("sweep", "design"), ("plot",),
          ("report",), ("cli",))
RANK = {name: rank for rank, names in enumerate(LAYERS) for name in names}


def modules():
    """Every Python module of the package but its top-level face, with its subpackage."""
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = path.relative_to(PACKAGE).parts
        if len(parts) > 1:
            yield path, parts[0]


def imported_subpackages(path):
    """The crw_sym subpackages ``path`` imports from, each with the line, by any absolute or
    relative import, at module level or inside a function."""
    package = ["crw_sym", *path.relative_to(PACKAGE).parent.parts]
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            base = package[:len(package) - node.level + 1] if node.level else []
            target = [*base, *(node.module.split(".") if node.module else [])]
            if target[:1] != ["crw_sym"]:
                continue
            if len(target) > 1:
                yield target[1], node.lineno
            else:
                for alias in node.names:
                    yield alias.name, node.lineno
        elif isinstance(node, ast.Import):
            for alias in node.names:
                parts = alias.name.split(".")
                if parts[0] == "crw_sym" and len(parts) > 1:
                    yield parts[1], node.lineno


def test_every_subpackage_is_a_layer():
    found = {p.parent.name for p in PACKAGE.glob("*/__init__.py")}
    assert found == set(RANK)


def test_no_module_imports_from_a_higher_layer_or_a_sibling():
    wrong = []
    for path, own in modules():
        for sub, line in imported_subpackages(path):
            if sub == own or sub in ("_kernel",):
                continue
            if sub not in RANK:
                wrong.append(f"{path.relative_to(PACKAGE)}:{line} imports crw_sym.{sub}, "
                             "which is no layer")
            elif RANK[sub] >= RANK[own]:
                wrong.append(f"{path.relative_to(PACKAGE)}:{line} ({own}) imports from "
                             f"{sub}, which is not below it")
    assert not wrong, "\n".join(wrong)


def test_every_module_is_on_the_map_in_docs_architecture():
    text = (ROOT / "docs" / "architecture.md").read_text()
    layers = "|".join(name for names in LAYERS for name in names)
    mapped = set(re.findall(rf"`((?:{layers})/[a-z_]+\.py)`", text))
    present = {p.relative_to(PACKAGE).as_posix() for p, _ in modules()
               if p.name not in ("__init__.py", "__main__.py")}
    assert present - mapped == set(), "modules missing from docs/architecture.md"
    assert mapped - present == set(), "docs/architecture.md names modules that do not exist"


def module_path(name):
    """The file of the crw_sym module ``name``, or None for a name that is no module."""
    path = PACKAGE.joinpath(*name.split(".")[1:])
    for candidate in (path.with_suffix(".py"), path / "__init__.py"):
        if candidate.exists():
            return candidate
    return None


def imported_modules(name):
    """The crw_sym modules the module ``name`` imports, at module level or inside a
    function."""
    path = module_path(name)
    package = name.split(".") if path.name == "__init__.py" else name.split(".")[:-1]
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            base = package[:len(package) - node.level + 1] if node.level else []
            target = ".".join([*base, *(node.module.split(".") if node.module else [])])
            if target.split(".")[0] == "crw_sym":
                for alias in node.names:
                    sub = f"{target}.{alias.name}"
                    yield sub if module_path(sub) else target
        elif isinstance(node, ast.Import):
            yield from (a.name for a in node.names if a.name.startswith("crw_sym."))


def test_the_answers_fingerprint_covers_every_module_that_computes_them():
    """design.answers.SOURCES holds each module of core, gait and design that the answers
    reach by imports, and util.differences: a change to any makes stored answers stale.
    The rest of util (checks, progress, executors, reprs) carries no numbers."""
    from crw_sym.design.answers import SOURCES
    reached, todo = set(), ["crw_sym.design.answers"]
    while todo:
        name = todo.pop()
        if name not in reached and module_path(name) is not None:
            reached.add(name)
            todo.extend(imported_modules(name))
    computing = {name for name in reached
                 if name.split(".")[1] in ("core", "gait", "design") and name.count(".") == 2}
    assert computing - {"crw_sym.design.answers"} - set(SOURCES) == set()
    assert "crw_sym.util.differences" in reached and "crw_sym.util.differences" in SOURCES
