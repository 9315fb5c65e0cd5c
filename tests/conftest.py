from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
MODELS = ROOT / "models"


@pytest.fixture
def reference_model_path():
    return MODELS / "fgdpsts.toml"


@pytest.fixture
def spur_pair_path():
    return MODELS / "spur_pair.toml"
