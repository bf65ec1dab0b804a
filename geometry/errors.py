"""The one error type every stage raises for bad input or an invalid design."""

from __future__ import annotations


class InputError(ValueError):
    """Bad input or a design that cannot be computed.

    field : the case key or quantity at fault, dotted (``rack.pressure_angle_drive_deg``)
    reason : one line saying why
    """

    def __init__(self, field: str, reason: str) -> None:
        super().__init__(f"{field}: {reason}")
        self.field, self.reason = field, reason
