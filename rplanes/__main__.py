"""Run the `rplanes` command as `python -m rplanes`."""

from rplanes.cli.main import main

raise SystemExit(main())
