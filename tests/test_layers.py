"""Issue 16: the import graph runs one way. Every import in the package (also those inside
functions) goes from a room to a room below it, in the layer order written in the package
docstring."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import freewing

PACKAGE = Path(freewing.__file__).resolve().parent


def layer_order() -> list[str]:
    """The rooms in the order of the docstring's "a -> b -> c" block, lowest first."""
    doc = freewing.__doc__
    block = doc.split("a room imports only from rooms below it", 1)[1].split("\n\n", 2)[1]
    rooms = [r.strip() for r in re.split(r"->", block.replace("\n", " ")) if r.strip()]
    assert all(re.fullmatch(r"[a-z_]+", r) for r in rooms), rooms
    return rooms


def room_of(module: str) -> str | None:
    """freewing.a.b -> a; the package itself -> None."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else None


def _is_room(name: str, root: Path) -> bool:
    return (root / name / "__init__.py").exists() or (root / f"{name}.py").exists()


def imports_of(path: Path, root: Path = PACKAGE) -> list[tuple[int, str, list[str]]]:
    """(line, absolute module, imported names) of every import statement in ``path``, a file
    of the package in folder ``root``."""
    rel = path.relative_to(root).with_suffix("")
    package = ["freewing", *rel.parts[:-1]]
    out = []
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            out += [(node.lineno, a.name, []) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            names = [a.name for a in node.names]
            if node.level:
                base = package[: len(package) - node.level + 1]
                module = ".".join(base + ([node.module] if node.module else []))
            else:
                module = node.module or ""
            if node.level and node.module is None and len(base) > 1:
                # "from . import x" inside a room: the room's own modules
                out += [(node.lineno, f"{module}.{n}", []) for n in names]
            elif module == "freewing" and any(_is_room(n, root) for n in names):
                # "from .. import validation": the room itself, not a name of the package
                out += [(node.lineno, f"freewing.{n}" if _is_room(n, root) else module,
                         [] if _is_room(n, root) else [n]) for n in names]
            else:
                out.append((node.lineno, module, names))
    return out


def violations(root: Path = PACKAGE) -> list[str]:
    """One line per import that breaks the layer order, in the package in folder ``root``."""
    order = layer_order()
    rank = {r: i for i, r in enumerate(order)}
    bad = []
    for path in sorted(root.rglob("*.py")):
        rel = path.relative_to(root)
        own = rel.parts[0] if len(rel.parts) > 1 else rel.stem
        if own == "__init__":
            continue  # the package itself: lazy exports of every room
        if own not in rank:
            bad.append(f"{rel}: room {own!r} is not in the layer order of freewing's docstring")
            continue
        for line, module, names in imports_of(path, root):
            if module != "freewing" and not module.startswith("freewing."):
                continue
            target = room_of(module)
            if target is None:
                if set(names) - {"__version__"}:
                    bad.append(f"{rel}:{line}: imports {names} from the package itself "
                               "(only __version__ may be read from it)")
                continue
            if target == own:
                continue
            if target not in rank:
                bad.append(f"{rel}:{line}: imports {module}, a room not in the layer order")
            elif rank[target] > rank[own]:
                bad.append(f"{rel}:{line}: {own} imports {module}, a higher room")
    return bad


def test_layer_order_names_every_room_once():
    order = layer_order()
    assert len(order) == len(set(order)), order
    rooms = {p.name for p in PACKAGE.iterdir() if (p / "__init__.py").exists()}
    rooms |= {p.stem for p in PACKAGE.glob("*.py") if p.stem != "__init__"}
    assert rooms <= set(order), rooms - set(order)


def test_no_room_imports_a_higher_one():
    assert violations() == []


def test_the_checker_sees_upward_imports(tmp_path):
    """Relative, absolute and function-level imports upward are all found (so that the test
    above can fail), imports within a room and downward are not."""
    core = tmp_path / "freewing" / "core"
    core.mkdir(parents=True)
    (core / "x.py").write_text(
        "from . import eom\nfrom ..errors import FreewingError\nimport numpy\n"
        "def f():\n    from ..report import figures\n"
        "from freewing.cli import app\nimport freewing.design.sweep\n"
        "from freewing import trim\nfrom .. import __version__\n")
    (tmp_path / "freewing" / "newroom.py").write_text("x = 1\n")
    bad = violations(tmp_path / "freewing")
    assert len(bad) == 5, bad
    assert sorted(b.split(":")[1] for b in bad[:4]) == ["5", "6", "7", "8"]
    assert "newroom" in bad[4]


# --- issue 23: no import circle between two files of the package, inside a room or not -------

#: Circles tolerated, each a set of files (relative to the package): none.
KNOWN_CIRCLES: tuple[frozenset[str], ...] = ()


def _file_of(module: str, root: Path) -> Path | None:
    """The file of module ``freewing.a.b`` in the package in folder ``root`` (a/b.py or
    a/b/__init__.py), None if it is not one of the package's modules."""
    parts = module.split(".")
    if parts[0] != "freewing":
        return None
    base = root.joinpath(*parts[1:])
    for path in (base.with_suffix(".py"), base / "__init__.py"):
        if len(parts) > 1 and path.exists():
            return path
    return root / "__init__.py" if len(parts) == 1 else None


def import_graph(root: Path = PACKAGE) -> dict[str, set[str]]:
    """file -> the files it imports (every import statement, also inside functions; a name
    imported from a package counts as its submodule where there is one), paths relative to
    ``root``."""
    graph: dict[str, set[str]] = {}
    for path in sorted(root.rglob("*.py")):
        targets = set()
        for _, module, names in imports_of(path, root):
            subs = [_file_of(f"{module}.{n}", root) for n in names]
            found = [s for s in subs if s is not None]
            if len(found) < len(names) or not names:
                found.append(_file_of(module, root))
            targets |= {f for f in found if f is not None and f != path}
        graph[path.relative_to(root).as_posix()] = {t.relative_to(root).as_posix()
                                                    for t in targets}
    return graph


def import_circles(root: Path = PACKAGE) -> list[frozenset[str]]:
    """The strongly connected sets of two or more files of the import graph (Tarjan)."""
    graph = import_graph(root)
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    out = []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            part = set()
            while True:
                w = stack.pop()
                on_stack.discard(w)
                part.add(w)
                if w == v:
                    break
            if len(part) > 1:
                out.append(frozenset(part))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_no_two_files_import_each_other():
    circles = [sorted(c) for c in import_circles() if c not in KNOWN_CIRCLES]
    assert circles == [], circles


def test_the_checker_sees_import_circles(tmp_path):
    """A circle through a function-level import, one of three files, and one through a name
    imported from a room's __init__ are found; a chain and a room's __init__ importing its
    own modules are not."""
    root = tmp_path / "freewing"
    room = root / "room"
    room.mkdir(parents=True)
    (root / "__init__.py").write_text("")
    files = {
        "__init__.py": "from . import a\n",
        "a.py": "from .b import x\n",
        "b.py": "def f():\n    from .a import y\n",
        "c.py": "from freewing.room import d\n",
        "d.py": "import freewing.room.e\n",
        "e.py": "from ..room.c import z\n",
        "f.py": "from .g import x\n",
        "g.py": "import numpy\n",
    }
    for name, text in files.items():
        (room / name).write_text(text)
    found = {frozenset(p.removeprefix("room/") for p in c) for c in import_circles(root)}
    assert found == {frozenset({"a.py", "b.py"}), frozenset({"c.py", "d.py", "e.py"})}
