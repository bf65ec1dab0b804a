"""One module per subcommand; each defines ``register(subparsers)``.

Modules here are discovered by ``pipelines.cli``; ``common`` holds the shared helpers.
"""
