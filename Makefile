# The two commands of the README.  Each creates .venv on a fresh machine
# (Python 3.11, the pinned packages of pyproject.toml) before it runs.
PYTHON ?= python3.11
VENV := .venv
STAMP := $(VENV)/.installed-$(shell cat pyproject.toml | sha256sum | cut -c1-12)
CORES ?= all

.PHONY: replicate all docs test lint test-slow test-slurm setup clean browser _replicate _all

setup: $(STAMP)

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(VENV)/bin/python -m pip install --quiet --upgrade pip
	$(VENV)/bin/python -m pip install --quiet -e '.[test,cluster,gym]'
	rm -f $(VENV)/.installed-* && touch $@

# the paper's replication (config/config.yaml) into results/; `pqrep timed`
# measures the whole command (results/benchmarks/command_replicate.tsv, cost.md)
replicate: $(STAMP) browser
	$(VENV)/bin/pqrep timed replicate -- $(MAKE) --no-print-directory _replicate

_replicate:
	$(VENV)/bin/snakemake --cores $(CORES)
	$(VENV)/bin/snakemake --report results/report.html

# every shipped study in the same results/: the paper, beyond it, the
# standard tasks and the reading search; a run two studies share is computed once
STUDIES := config/config.yaml $(wildcard config/studies/*.yaml)
all: $(STAMP) browser
	$(VENV)/bin/pqrep timed all -- $(MAKE) --no-print-directory _all

_all:
	$(VENV)/bin/snakemake --cores $(CORES) --configfile $(STUDIES)
	$(VENV)/bin/snakemake --configfile $(STUDIES) --report results/report.html

# docs/figures/, docs/results/, docs/article.md (with the measured cost) and
# its PDF, docs/replication.md, docs/cost.md and the README's findings from
# results/ (after make all; a tree some shipped study did not make is refused)
docs: $(STAMP) browser
	$(VENV)/bin/pqrep docs results --docs docs --readme README.md

# the workflow prints results/article.pdf with Debian's Chromium; the report's
# and the reading search page's browser tests render them in it (the page's
# through its driver, chromium-driver); installed here when missing and this
# is root (elsewhere the PDF's rule says how to get it, the tests are skipped)
test: $(STAMP) browser lint
	$(VENV)/bin/python -m pytest -m "not slow and not slurm"

# pyflakes and bugbear over the code and the tests ([tool.ruff] in pyproject.toml)
lint: $(STAMP)
	$(VENV)/bin/ruff check .

# the tests of over a minute each (two fresh clones, each compiling every kernel)
test-slow: $(STAMP)
	$(VENV)/bin/python -m pytest -m "slow and not slurm"

# the SLURM path on a one-node SLURM with accounting, started (and stopped) by
# tests/slurm/one_node.sh; as root, it installs Debian's packages when missing
test-slurm: $(STAMP)
	$(VENV)/bin/python -m pytest -m slurm -n 0 -s

browser:
	@{ command -v chromium && command -v chromedriver; } >/dev/null || [ "$$(id -u)" != 0 ] || \
		{ apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium chromium-driver >/dev/null; }

clean:
	rm -rf results logs .snakemake
