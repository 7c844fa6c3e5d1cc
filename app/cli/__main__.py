"""``python -m app.cli``: the command line."""

from scoopcell.app.cli.main import main

raise SystemExit(main())
