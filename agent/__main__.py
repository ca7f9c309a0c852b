"""`python -m agent` runs the same command line as the `youbot-agent` script."""

from agent.cli import main

raise SystemExit(main())
