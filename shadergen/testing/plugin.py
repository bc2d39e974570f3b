"""The pytest plugin (entry point `pytest11`): `--update-golden` and `shader_golden`.

The option may already be registered by a project's own conftest (this repository's
is): both then mean the same thing, and whichever came first stays.  A test whose
calls all passed, but whose golden folder holds entries no call compared any more,
fails at teardown; `--update-golden` removes them.
"""

from __future__ import annotations

import contextlib
import re
import shutil
from collections.abc import Iterator
from pathlib import Path

import pytest

from shadergen.testing.golden import ShaderGolden

_OUTCOME = pytest.StashKey[bool]()


def pytest_addoption(parser: pytest.Parser) -> None:
    with contextlib.suppress(ValueError):  # a conftest registered it first: same meaning
        parser.addoption("--update-golden", action="store_true",
                         help="write or refresh golden files from the current output "
                              "(then review the diff)")


@pytest.hookimpl(wrapper=True)
def pytest_runtest_makereport(item: pytest.Item, call: pytest.CallInfo):
    report = yield
    if report.when == "call":
        item.stash[_OUTCOME] = report.passed
    return report


def _folder_name(nodeid: str) -> str:
    """`tests/test_x.py::Class::test_y[a/b]` -> `Class.test_y[a_b]`: a safe folder name."""
    name = ".".join(nodeid.split("::")[1:])
    return re.sub(r"[^A-Za-z0-9._\[\]-]", "_", name)


@pytest.fixture
def shader_golden(request: pytest.FixtureRequest,
                  tmp_path: Path) -> Iterator[ShaderGolden]:
    """Build surfaces and render scenes, compared with `<test dir>/golden/<module>/<test>/`."""
    test_file = Path(request.path)
    folder = test_file.parent / "golden" / test_file.stem / _folder_name(request.node.nodeid)
    golden = ShaderGolden(folder, test_file.parent,
                          bool(request.config.getoption("--update-golden")), tmp_path)
    yield golden
    stale = golden.stale()
    if golden.update:
        for path in stale:
            shutil.rmtree(path) if path.is_dir() else path.unlink()
    elif stale and request.node.stash.get(_OUTCOME, False):
        pytest.fail(f"golden entries no call of this test compares any more: "
                    f"{', '.join(p.name for p in stale)} in {folder} "
                    "(pytest --update-golden removes them)", pytrace=False)
