"""The [impact] section of a case file (owned by the impact stage)."""

from pipelines.config import Field

SECTION: dict[str, Field] = {}
