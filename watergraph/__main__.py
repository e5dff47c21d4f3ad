"""``python -m watergraph`` runs the CLI."""

from .cli import main

raise SystemExit(main())
