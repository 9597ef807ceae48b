"""No import cycle among umcvae's modules at module level (imports inside functions run later and
are left out; `from package import submodule` depends on the submodule, not the package)."""
import ast
import os

EXPORT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", "export"))


def module_graph() -> dict:
    files = {}
    for folder, _, names in os.walk(os.path.join(EXPORT, "umcvae")):
        for f in names:
            if f.endswith(".py"):
                mod = os.path.relpath(os.path.join(folder, f), EXPORT)[:-3].replace(os.sep, ".")
                files[mod.removesuffix(".__init__")] = os.path.join(folder, f)
    graph = {}
    for mod, path in files.items():
        deps = set()
        with open(path, encoding="utf-8") as f:
            tree = ast.parse(f.read())
        for node in tree.body:
            if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("umcvae"):
                subs = {f"{node.module}.{a.name}" for a in node.names} & set(files)
                deps |= subs if subs else {node.module}
            elif isinstance(node, ast.Import):
                deps |= {a.name for a in node.names if a.name.startswith("umcvae")}
        graph[mod] = {d for d in deps if d in files and d != mod}
    return graph


def cycles(graph: dict) -> list:
    """Strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on, out, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in graph:
        if v not in index:
            visit(v)
    return out


def test_the_checker_finds_a_cycle():
    assert cycles({"a": {"b"}, "b": {"a"}, "c": set()}) == [["a", "b"]]


def test_no_module_level_import_cycle():
    graph = module_graph()
    assert "umcvae.motion.run" in graph and "umcvae.diagnose_terms" in graph
    assert cycles(graph) == []
