"""The [ltca] section of a case file (owned by the ltca stage)."""

from pipelines.config import Field

SECTION: dict[str, Field] = {}
