"""The results store of a sweep: one JSON file per finished case, written
the moment it finishes (write to a temporary name, then rename, so that a
killed process leaves either a whole file or none)."""

from __future__ import annotations

import json
import os
from pathlib import Path


class Store:
    def __init__(self, folder: str | Path):
        self.folder = Path(folder) / "cases"
        self.folder.mkdir(parents=True, exist_ok=True)

    def path(self, key: str) -> Path:
        return self.folder / f"{key}.json"

    def has(self, key: str) -> bool:
        return self.path(key).exists()

    def get(self, key: str) -> dict:
        return json.loads(self.path(key).read_text())

    def put(self, row: dict) -> None:
        final = self.path(row["key"])
        partial = final.with_suffix(f".{os.getpid()}.part")
        partial.write_text(json.dumps(row, indent=1, default=float))
        os.replace(partial, final)
