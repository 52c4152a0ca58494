"""Every function of a module that scripts/mutation.sh scores is one mutmut mutates, or is listed as unreached, why.

mutmut 3 leaves every decorated function alone but those with a lone ``@staticmethod`` or ``@classmethod`` (its
``file_mutation.py``): a numba kernel written as ``@njit`` gets no mutant, and its module's score says nothing about it.
tests/mutation.yaml lists each such function of a scored module under ``unreached`` with the reason; this test fails
on one missing there, and on one listed there that mutmut does reach (or that is gone).
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest
import yaml

from conftest import REPO

MODULES = yaml.safe_load((REPO / "tests" / "mutation.yaml").read_text())["modules"]
MUTATED_DECORATORS = {"staticmethod", "classmethod"}


def unreached_functions(source: str) -> list[str]:
    """The functions and methods of ``source`` (``Class.method``) that mutmut does not mutate: decorated ones."""
    names = []

    def visit(node: ast.AST, prefix: str) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.ClassDef):
                visit(child, f"{prefix}{child.name}.")
            elif isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef)):
                decorators = child.decorator_list
                if decorators and not (len(decorators) == 1 and isinstance(decorators[0], ast.Name)
                                       and decorators[0].id in MUTATED_DECORATORS):
                    names.append(prefix + child.name)

    visit(ast.parse(source), "")
    return names


def test_decorated_functions_are_the_unreached_ones_but_a_lone_staticmethod_or_classmethod():
    source = ("@njit(cache=True)\ndef kernel(x):\n    return x\n\ndef plain(x):\n    return x\n\n"
              "register_jitable(plain)\n\nclass A:\n    @staticmethod\n    def s():\n        pass\n\n"
              "    @classmethod\n    def c(cls):\n        pass\n\n    @property\n    def p(self):\n        pass\n\n"
              "    @staticmethod\n    @functools.cache\n    def both():\n        pass\n")
    assert unreached_functions(source) == ["kernel", "A.p", "A.both"]


@pytest.mark.parametrize("module", sorted(MODULES))
def test_every_function_of_a_scored_module_is_mutated_or_listed_as_unreached(module):
    path = REPO / "src" / module.split("/")[0] / Path(module)
    listed = MODULES[module].get("unreached") or {}
    assert sorted(unreached_functions(path.read_text())) == sorted(listed), \
        "tests/mutation.yaml's unreached list differs from the functions mutmut leaves alone"
