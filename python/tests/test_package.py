"""The package itself: its version is the crate's, its registry is the library's, and its
type stubs name everything it exports."""

import ast
import re
from importlib import metadata
from pathlib import Path

import marrt
from conftest import REPO


def crate_version():
    text = (REPO / "Cargo.toml").read_text()
    package = text.split("[package]", 1)[1].split("\n[", 1)[0]
    return re.search(r'^version\s*=\s*"([^"]+)"', package, re.M).group(1)


def test_the_version_is_the_crates():
    assert marrt.__version__ == crate_version()
    assert metadata.version("marrt") == crate_version()


def test_algorithms_lists_the_registry_with_its_declarations(cli):
    listed = marrt.algorithms()
    names = [a["name"] for a in listed]
    assert len(names) == len(set(names))
    text = cli("algorithms").stdout
    # The command line lists the same solvers, in the same order, with the same lines.
    cli_names = [line.split()[0] for line in text.splitlines() if line and not line.startswith(" ")]
    assert names == cli_names
    for a in listed:
        assert set(a) == {"name", "description", "capabilities", "objectives", "params"}
        assert f"{a['name']} " in text and a["description"] in text
        assert "cost" in a["objectives"]
        for p in a["params"]:
            assert set(p) == {"name", "default", "accepts", "help"}
            assert f"-P {p['name']}={p['default']}" in text and p["help"] in text


def test_the_stubs_declare_every_export():
    stubs = Path(marrt.__file__).with_name("__init__.pyi")
    tree = ast.parse(stubs.read_text())
    declared = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    declared |= {t.id for n in tree.body if isinstance(n, ast.AnnAssign) for t in [n.target]}
    assert set(marrt.__all__) <= declared, set(marrt.__all__) - declared
    for cls in (marrt.Problem, marrt.SolveResult):
        body = next(n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == cls.__name__)
        members = {n.name for n in body.body if isinstance(n, ast.FunctionDef)}
        public = {m for m in dir(cls) if not m.startswith("_")}
        assert public <= members, (cls.__name__, public - members)
    assert Path(marrt.__file__).with_name("py.typed").exists()
