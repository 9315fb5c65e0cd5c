"""What the loader and the key reference know of a kind of element."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from fgmbs.model.schema import Key


@dataclass(frozen=True)
class ElementKind:
    """A kind of element as the model file holds it."""

    table: str  # the model file's [[table]]
    doc: str  # what the table holds, one line
    schema: dict[str, Key]  # its keys (the SI names of the keys are the element's fields)
    make: Callable[[dict], Any]  # the element from the table's values in SI
