"""The [dynamics] section of a case file (owned by the dynamics stage)."""

from pipelines.config import Field

SECTION: dict[str, Field] = {}
