"""`python -m agent` runs the same command line as the `youbot-agent` script."""

from agent.cli.main import main

raise SystemExit(main())
