"""The [fem] section of a case file (owned by the fem stage)."""

from pipelines.config import Field

SECTION: dict[str, Field] = {}
