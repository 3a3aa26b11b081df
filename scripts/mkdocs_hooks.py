"""MkDocs hook: list the generated env pages (``docs/envs/<family>.md``) under "Environments"
in the nav, in the order of their index (``docs/envs/index.md``, written by ``env_pages.py``)."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any


def on_config(config: Any) -> Any:
    index = Path(config["docs_dir"], "envs", "index.md")
    if not index.exists():
        raise RuntimeError(f"{index} is missing: scripts/docs.sh writes it (scripts/env_pages.py)")
    pages = re.findall(r"\]\(([\w-]+)\.md\)", index.read_text())
    for entry in config["nav"]:
        if isinstance(entry, dict) and "Environments" in entry:
            entry["Environments"] = ["envs/index.md", *(f"envs/{slug}.md" for slug in pages)]
    return config
