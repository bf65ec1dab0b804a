"""fem stage."""
