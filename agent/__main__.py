"""`python -m agent` runs the same command line as the `youbot-agent` script."""

from agent.cli.entry import main

raise SystemExit(main())
