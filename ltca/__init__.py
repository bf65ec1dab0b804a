"""ltca stage."""
