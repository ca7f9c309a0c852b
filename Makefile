# Two entry points a newcomer needs: `make run` (the default episode) and `make test`.
PYTHON ?= python3
VENV ?= .venv
BIN := $(VENV)/bin
OUT ?= out/default

.PHONY: install run test lint browser screenshot arena-tables bench clean

$(BIN)/youbot-agent: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[test]'
	@touch $@

install: $(BIN)/youbot-agent

run: install
	$(BIN)/youbot-agent run --out $(OUT)

lint: install
	$(BIN)/ruff check .

# The viewer's browser test drives Debian's Chromium headless (tests/agent/test_view_browser.py).
browser:
	@command -v chromium >/dev/null 2>&1 || { \
	  echo "make: installing Debian's chromium for the browser test (apt-get, as root)"; \
	  apt-get update -q && DEBIAN_FRONTEND=noninteractive \
	    apt-get install -y -q --no-install-recommends chromium; }

# Renews docs/viewer.png (the README's picture) from the browser test's page.
screenshot: install browser
	YOUBOT_AGENT_SCREENSHOT=$(CURDIR)/docs/viewer.png $(BIN)/python -m pytest -q \
	  tests/agent/test_view_browser.py

# Renews the path-length tables shipped beside the arena files (domains/navgraph.py);
# tests/domains/test_navgraph_table.py fails when one no longer matches its arena.
arena-tables: install
	$(BIN)/python -c "import glob; from domains.arena import load_arena; \
	from domains.navgraph import write_table; \
	[print(write_table(load_arena(f))) for f in sorted(glob.glob('domains/*/arena-*.yaml'))]"

test: install lint browser
	$(BIN)/python -m pytest -q

clean:
	rm -rf $(VENV) out .pytest_cache .ruff_cache
