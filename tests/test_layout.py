"""The Rust crates' modules import each other without cycles (architecture issue): a module that
needs a sibling's helper takes it from a common parent, never from a module that imports it back.
Doc links and comments do not count as imports."""

import re
from pathlib import Path

import pytest

CRATES = Path(__file__).resolve().parents[1] / "crates"


def module_graph(src: Path) -> dict[str, set[str]]:
    modules = {}
    for path in src.rglob("*.rs"):
        name = str(path.relative_to(src).with_suffix("")).replace("/mod", "").replace("/", "::")
        code = "\n".join(line for line in path.read_text().splitlines() if not line.strip().startswith("//"))
        deps = set(re.findall(r"crate::([a-z_]+(?:::[a-z_]+)*)", code))
        parent = name.rsplit("::", 1)[0] if "::" in name else ""
        deps |= {f"{parent}::{d}" if parent else d for d in re.findall(r"super::([a-z_]+)", code)}
        modules[name] = deps

    def resolve(dep: str) -> str | None:
        parts = dep.split("::")
        for k in range(len(parts), 0, -1):
            if "::".join(parts[:k]) in modules:
                return "::".join(parts[:k])
        return None

    return {m: {r for d in deps if (r := resolve(d)) and r != m} for m, deps in modules.items()}


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan)."""
    index, low, stack, on_stack, found = {}, {}, [], set(), []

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
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in graph:
        if v not in index:
            visit(v)
    return found


@pytest.mark.parametrize("crate", sorted(p.name for p in CRATES.iterdir() if (p / "src").is_dir()))
def test_no_import_cycles(crate):
    assert cycles(module_graph(CRATES / crate / "src")) == []


def test_the_check_finds_a_cycle():
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


# Small files, one concept each; functions a reader takes in at once. The hot kernels are exempt:
# the block and two-wire LU recurrences are written the way their algorithms are (one sweep with
# its pivot blocks, one function per sweep); splitting them would hide the recurrence, and
# they are guarded by the solver equivalence and benchmark runs instead.
MAX_FILE_LINES = 400
MAX_FUNCTION_LINES = 80
KERNELS = {"catenary-core/src/linalg/block_lu.rs", "catenary-core/src/linalg/wire_lu.rs"}
RUST_FN = re.compile(r"^(\s*)(?:pub(?:\([a-z]+\))? )?(?:unsafe )?fn (\w+)")


def rust_sources():
    return sorted(p for p in CRATES.glob("*/src/**/*.rs") if str(p.relative_to(CRATES)) not in KERNELS)


def long_rust_functions(path: Path) -> list[tuple[str, int]]:
    lines = path.read_text().splitlines()
    found = []
    for i, line in enumerate(lines):
        m = RUST_FN.match(line)
        if m and not line.rstrip().endswith(";"):
            end = next((j for j in range(i + 1, len(lines)) if lines[j] == m.group(1) + "}"), i)
            if end - i > MAX_FUNCTION_LINES:
                found.append((m.group(2), end - i))
    return found


def test_no_source_file_is_too_long():
    python = sorted((CRATES.parent / "python").rglob("*.py"))
    long = {str(p): n for p in rust_sources() + python if (n := len(p.read_text().splitlines())) > MAX_FILE_LINES}
    assert long == {}, f"over {MAX_FILE_LINES} lines: split by concept"


def test_no_function_is_too_long():
    import ast

    long = {str(p): f for p in rust_sources() if (f := long_rust_functions(p))}
    for p in sorted((CRATES.parent / "python").rglob("*.py")):
        for node in ast.walk(ast.parse(p.read_text())):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                if node.end_lineno - node.lineno > MAX_FUNCTION_LINES:
                    long.setdefault(str(p), []).append((node.name, node.end_lineno - node.lineno))
    assert long == {}, f"functions over {MAX_FUNCTION_LINES} lines"


def test_the_length_check_finds_a_long_function(tmp_path):
    body = "\n".join(f"    let x{i} = {i};" for i in range(MAX_FUNCTION_LINES + 1))
    (tmp_path / "long.rs").write_text(f"pub fn long() {{\n{body}\n}}\n")
    assert long_rust_functions(tmp_path / "long.rs") == [("long", MAX_FUNCTION_LINES + 2)]


def test_examples_use_only_the_public_api():
    """No example reaches into a private part of the package (a module or name with a leading
    underscore): what an example shows, a user can write."""
    import ast

    private = {}
    for path in sorted((CRATES.parent / "examples").glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            names = []
            if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("catenary_rt"):
                names = [node.module, *(f"{node.module}.{a.name}" for a in node.names)]
            elif isinstance(node, ast.Import):
                names = [a.name for a in node.names if a.name.startswith("catenary_rt")]
            elif isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.value.id == "crt":
                names = [f"catenary_rt.{node.attr}"]
            bad = [n for n in names if any(part.startswith("_") for part in n.split(".")[1:])]
            if bad:
                private.setdefault(path.name, []).extend(bad)
    assert private == {}
