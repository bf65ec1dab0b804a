"""CLI, case loader, cache and orchestration: the only package that touches files."""
