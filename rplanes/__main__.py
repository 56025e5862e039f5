"""Run the `rplanes` command as `python -m rplanes`."""

from rplanes.cli import main

raise SystemExit(main())
