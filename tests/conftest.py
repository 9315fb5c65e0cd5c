import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
MODELS = ROOT / "models"


@pytest.fixture(autouse=True, scope="session")
def private_ltca_cache(tmp_path_factory):
    """Computed stiffness curves go to a folder of this test session (scripts
    run by the tests inherit it), never to the user's cache."""
    os.environ["FGMBS_CACHE_DIR"] = str(tmp_path_factory.mktemp("fgmbs-cache"))


@pytest.fixture
def reference_model_path():
    return MODELS / "fgdpsts.toml"


@pytest.fixture
def spur_pair_path():
    return MODELS / "spur_pair.toml"
