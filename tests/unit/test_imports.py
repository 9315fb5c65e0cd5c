"""Every module of the package imports on its own in a fresh interpreter (no import cycle hides behind the
order in which the suite happens to import them), and no physics module pulls in the model-file loader:
physics reads the data classes, the loader calls physics, never the other way round."""

import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[2] / "fgmbs"
MODULES = sorted(
    ".".join(p.relative_to(PACKAGE.parent).with_suffix("").parts).removesuffix(".__init__")
    for p in PACKAGE.rglob("*.py")
)


def fresh_import(module: str) -> subprocess.CompletedProcess:
    check = f"import sys, {module}; print('fgmbs.model.loader' in sys.modules)"
    return subprocess.run([sys.executable, "-c", check], capture_output=True, text=True, check=False)


@pytest.fixture(scope="module")
def imported():
    with ThreadPoolExecutor(max_workers=4) as pool:  # each import is its own interpreter
        return dict(zip(MODULES, pool.map(fresh_import, MODULES)))


@pytest.mark.parametrize("module", MODULES)
def test_module_imports_alone(imported, module):
    result = imported[module]
    assert result.returncode == 0, result.stderr.strip().splitlines()[-1]


@pytest.mark.parametrize("module", [m for m in MODULES if m.startswith("fgmbs.physics")])
def test_physics_imports_no_loader(imported, module):
    assert imported[module].stdout.strip() == "False", f"{module} imports fgmbs.model.loader"
