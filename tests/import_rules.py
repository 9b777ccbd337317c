"""The dependency rules of docs/design.md, checked two ways on a source tree:

- `import_violations`: every import statement of every module (top level or inside a function),
  read with `ast`, against the rules of `RULES`;
- `fresh_import_failures`: each module imported alone in a fresh process (forked from a server that
  has loaded only third-party packages), the packages a rule forbids it blocked by an import hook,
  and what it loaded listed afterwards.
"""

from __future__ import annotations

import ast
import json
import os
import subprocess
import sys
from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

OFFLINE = ("gaitlab", "casadi", "toppra", "rerun", "matplotlib")


@dataclass(frozen=True)
class Rule:
    """Modules under `where` (a module prefix) may not import any of `forbidden` (top-level names or
    module prefixes), unless they are under one of `except_under`."""

    where: str
    forbidden: tuple[str, ...]
    except_under: tuple[str, ...] = ()
    reason: str = ""


RULES = (
    Rule("", ("mujoco",), ("runtime.sim",), "only runtime/sim/ imports mujoco"),
    Rule("controllers", ("runtime", "gaitlab"), (), "controllers take arrays, not the runtime's objects"),
    Rule("runtime", OFFLINE, (), "the on-board side never loads the offline toolchain"),
    Rule("controllers", OFFLINE, (), "the on-board side never loads the offline toolchain"),
    Rule("", ("rerun",), ("gaitlab.present.rerun",), "rerun only in the rerun recordings"),
    Rule("", ("matplotlib",), ("gaitlab.present.report.plots",), "matplotlib only in the report's plots"),
)


def _applies(rule: Rule, module: str) -> bool:
    inside = module == rule.where or module.startswith(rule.where + ".") or not rule.where
    exempt = any(module == e or module.startswith(e + ".") for e in rule.except_under)
    return inside and not exempt


def _matches(imported: str, forbidden: str) -> bool:
    return imported == forbidden or imported.startswith(forbidden + ".")


def modules(
    root: Path, packages: tuple[str, ...] = ("controllers", "runtime", "gaitlab")
) -> Iterator[tuple[str, Path]]:
    """(dotted module name, file) of every module of `packages` under `root` (but `__main__`, which runs)."""
    for package in packages:
        for path in sorted((root / package).rglob("*.py")):
            if path.name == "__main__.py":
                continue
            parts = path.relative_to(root).with_suffix("").parts
            yield ".".join(parts[:-1] if parts[-1] == "__init__" else parts), path


def _imports(path: Path, module: str) -> Iterator[tuple[int, str]]:
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield node.lineno, alias.name
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parent = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join([*parent, base] if base else parent)
            yield node.lineno, base


def import_violations(root: Path) -> list[str]:
    """`file:line: module imports X (reason)` for every import statement a rule forbids."""
    found = []
    for module, path in modules(root):
        for line, imported in _imports(path, module):
            for rule in RULES:
                if _applies(rule, module) and any(_matches(imported, f) for f in rule.forbidden):
                    found.append(
                        f"{path.relative_to(root)}:{line}: {module} imports {imported} ({rule.reason})"
                    )
    return found


WARM = ("numpy", "numba", "scipy", "pinocchio", "casadi", "pydantic", "yaml", "jsonschema")
"""Third-party packages an import server loads once, before it forks a child per module, where no
rule blocks them for the modules it serves: a fresh interpreter for each module would spend most of
its time loading these (numba alone takes 1.7 s). toppra is not among them: it loads matplotlib. None of our own packages is ever preloaded, so a
cycle or a missing name among them still fails the child's import."""

_SERVER = """
import importlib, importlib.abc, json, os, sys
blocked = set(json.loads(sys.argv[1]))
for name in json.loads(sys.argv[2]):
    try:
        importlib.import_module(name)
    except ImportError:
        pass
leaked = {m.split(".")[0] for m in sys.modules} & blocked
if leaked:
    sys.exit(f"a preloaded package loads {sorted(leaked)}, which these modules may not load")
class Block(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in blocked:
            raise ImportError(f"{name} is blocked for this module (a dependency rule)")
        return None
for line in sys.stdin:
    read, write = os.pipe()
    child = os.fork()
    if child == 0:
        os.close(read)
        os.dup2(os.open(os.devnull, os.O_WRONLY), 1)  # what the module prints is not an answer
        sys.meta_path.insert(0, Block())
        try:
            importlib.import_module(line.strip())
            answer = {"loaded": sorted({m.split(".")[0] for m in sys.modules})}
        except BaseException as error:
            answer = {"error": f"{type(error).__name__}: {error}"}
        os.write(write, json.dumps(answer).encode())
        os._exit(0)
    os.close(write)
    with os.fdopen(read) as pipe:
        answer = pipe.read()
    os.waitpid(child, 0)
    print(answer or json.dumps({"error": "the import crashed its process"}), flush=True)
"""


class _ImportServer:
    """A process that imports one module at a time, each in a child forked from it (`_SERVER`), with
    `blocked` packages blocked and the allowed `WARM` ones preloaded."""

    def __init__(self, root: Path, blocked: tuple[str, ...]):
        warm = [name for name in WARM if name not in blocked]
        self.process = subprocess.Popen(
            [sys.executable, "-c", _SERVER, json.dumps(blocked), json.dumps(warm)],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
            cwd=root,
            env={**os.environ, "PYTHONPATH": str(root), "OPENBLAS_NUM_THREADS": "1"},
        )

    def load(self, module: str) -> dict[str, object]:
        """The packages the module's import loaded ("loaded"), or why it failed ("error")."""
        assert self.process.stdin is not None and self.process.stdout is not None
        self.process.stdin.write(module + "\n")
        self.process.stdin.flush()
        line = self.process.stdout.readline()
        return json.loads(line) if line else {"error": f"import server exited {self.process.wait()}"}

    def close(self) -> None:
        assert self.process.stdin is not None
        self.process.stdin.close()
        self.process.wait(timeout=60)


def _blocked_for(module: str) -> tuple[str, ...]:
    """Top-level packages a module may not load, even indirectly, at import."""
    blocked: set[str] = set()
    for rule in RULES:
        if _applies(rule, module):
            blocked.update(f for f in rule.forbidden if "." not in f and not module.startswith(f))
    if module.startswith("gaitlab"):
        blocked.add("mujoco")  # offline modules import runtime.sim only inside functions
    return tuple(sorted(blocked))


def fresh_import_failures(root: Path, packages: tuple[str, ...], jobs: int = 2) -> list[str]:
    """Import each module of `packages` alone in a fresh process with `root` first on the path (a
    child of an import server, `_ImportServer`), the packages a rule forbids it blocked; a message for
    each that fails or loads one anyway."""
    by_blocked: dict[tuple[str, ...], list[str]] = {}
    for module, _ in modules(root, packages):
        by_blocked.setdefault(_blocked_for(module), []).append(module)
    work = [(blocked, names[i::jobs]) for blocked, names in by_blocked.items() for i in range(jobs)]

    def check(item: tuple[tuple[str, ...], list[str]]) -> list[str]:
        blocked, names = item
        if not names:
            return []
        server, messages = _ImportServer(root, blocked), []
        try:
            for module in names:
                answer = server.load(module)
                if "error" in answer:
                    messages.append(f"{module}: does not import alone: {answer['error']}")
                    continue
                loaded = answer["loaded"]
                assert isinstance(loaded, list)
                wrong = sorted(set(loaded) & set(blocked))
                if wrong:
                    messages.append(f"{module}: loads {', '.join(wrong)}")
        finally:
            server.close()
        return messages

    with ThreadPoolExecutor(max_workers=jobs) as pool:
        return sorted(message for messages in pool.map(check, work) for message in messages)
