# The shipped stubs (hfgrid/__init__.pyi) against the built module: the same public names, and for
# every function and method the same parameter names as the signatures pybind11 writes into the
# docstrings ("name(arg: type = default, ...) -> ret").
import ast
import inspect
import pathlib
import re

import hfgrid

STUB = pathlib.Path(hfgrid.__file__).with_name("__init__.pyi")
# names the module leaves out when a component is not built
OPTIONAL = {
    "has_emulator": {"Emulator", "SettleResult"},
    "has_sweep": {"run_sweep", "sweep_executable"},
    "has_chip": {"Chip", "ChipReadout", "ChipPlanQuery", "ChipPlanResponse"},
}


def stub_tree():
    return ast.parse(STUB.read_text())


def stub_names(tree):
    names = {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names[node.name] = node
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names[node.target.id] = node
        elif isinstance(node, ast.Assign):
            for t in node.targets:
                names[t.id] = node
    return {n: v for n, v in names.items() if not n.startswith("_") or n == "__version__"}


def module_names():
    out = {n for n in dir(hfgrid) if not n.startswith("_") and not inspect.ismodule(getattr(hfgrid, n))}
    return out | {"__version__"}


def split_top(text):
    """Splits a parameter list at the commas outside brackets."""
    parts, depth, cur = [], 0, ""
    for ch in text:
        if ch in "([{":
            depth += 1
        elif ch in ")]}":
            depth -= 1
        if ch == "," and depth == 0:
            parts.append(cur)
            cur = ""
        else:
            cur += ch
    if cur.strip():
        parts.append(cur)
    return parts


def doc_params(obj, name):
    """Parameter names of pybind11's signature line `name(a: T, b: U = x) -> R`."""
    doc = obj.__doc__ or ""
    m = re.match(re.escape(name) + r"\((.*)\) ->", doc.splitlines()[0] if doc else "")
    assert m, f"{name}: no pybind11 signature in {doc[:80]!r}"
    return [p.split(":")[0].split("=")[0].strip() for p in split_top(m.group(1))]


def stub_params(fn):
    a = fn.args
    return [x.arg for x in a.posonlyargs + a.args + a.kwonlyargs]


def test_public_names_agree():
    stub = set(stub_names(stub_tree()))
    mod = module_names()
    expected = set(stub)
    for flag, names in OPTIONAL.items():
        if not getattr(hfgrid, flag):
            expected -= names
    assert mod - expected == set(), "in the module, not in the stub"
    assert expected - mod == set(), "in the stub, not in the module"


def test_signatures_agree():
    checked = 0
    for name, node in stub_names(stub_tree()).items():
        if not hasattr(hfgrid, name):
            continue
        obj = getattr(hfgrid, name)
        if isinstance(node, ast.FunctionDef):
            assert doc_params(obj, name) == stub_params(node), name
            checked += 1
        elif isinstance(node, ast.ClassDef):
            stub_members = {n.name: n for n in node.body if isinstance(n, ast.FunctionDef)}
            is_prop = {n for n, f in stub_members.items()
                       if any(isinstance(d, ast.Name) and d.id == "property" for d in f.decorator_list)}
            stub_attrs = {n.target.id for n in node.body if isinstance(n, ast.AnnAssign)}
            mod_members = {n for n in vars(obj) if not n.startswith("_") or n in ("__init__", "__bool__")}
            mod_members -= {"__init__"} if "__init__" not in stub_members and not issubclass(obj, BaseException) else set()
            if issubclass(obj, BaseException):
                continue
            assert mod_members == set(stub_members) | stub_attrs, name
            for mname, fn in stub_members.items():
                member = inspect.getattr_static(obj, mname)
                if mname in is_prop:
                    assert isinstance(member, property), f"{name}.{mname} is not a property"
                    continue
                target = member.__func__ if isinstance(member, staticmethod) else member
                params = doc_params(target, mname)
                assert params == stub_params(fn), f"{name}.{mname}"
                checked += 1
            for attr in stub_attrs:
                assert isinstance(inspect.getattr_static(obj, attr), property), f"{name}.{attr}"
    assert checked > 30
