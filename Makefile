# The two commands of the README.  Each creates .venv on a fresh machine
# (Python 3.11, the pinned packages of pyproject.toml) before it runs.
PYTHON ?= python3.11
VENV := .venv
STAMP := $(VENV)/.installed-$(shell cat pyproject.toml | sha256sum | cut -c1-12)
CORES ?= all

.PHONY: replicate beyond readings tasks test test-slow setup clean browser

setup: $(STAMP)

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(VENV)/bin/python -m pip install --quiet --upgrade pip
	$(VENV)/bin/python -m pip install --quiet -e '.[test,cluster,gym]'
	rm -f $(VENV)/.installed-* && touch $@

replicate: $(STAMP)
	$(VENV)/bin/snakemake --cores $(CORES)
	$(VENV)/bin/snakemake --report results/report.html

# the studies beyond the paper (config/beyond.yaml) in a folder of their own:
# beyond/results/, beyond/results/report.html
BEYOND := -s $(CURDIR)/Snakefile --directory beyond --configfile $(CURDIR)/config/beyond.yaml
beyond: $(STAMP)
	$(VENV)/bin/snakemake $(BEYOND) --cores $(CORES)
	$(VENV)/bin/snakemake $(BEYOND) --report results/report.html

# the report's browser test renders it in Debian's Chromium, installed here
# when missing and this is root (elsewhere the test says it is skipped)
# the reading search of SPEC 8 (config/readings.yaml) into readings/results/
READINGS := -s $(CURDIR)/Snakefile --directory readings --configfile $(CURDIR)/config/readings.yaml
readings: $(STAMP)
	$(VENV)/bin/snakemake $(READINGS) --cores $(CORES)
	$(VENV)/bin/snakemake $(READINGS) --report results/report.html

# the learners on standard tasks of the field (config/tasks.yaml, issue 17)
# into tasks/results/
TASKS := -s $(CURDIR)/Snakefile --directory tasks --configfile $(CURDIR)/config/tasks.yaml
tasks: $(STAMP)
	$(VENV)/bin/snakemake $(TASKS) --cores $(CORES)
	$(VENV)/bin/snakemake $(TASKS) --report results/report.html

test: $(STAMP) browser
	$(VENV)/bin/python -m pytest -m "not slow"

# the tests of over a minute each (two fresh clones, each compiling every kernel)
test-slow: $(STAMP)
	$(VENV)/bin/python -m pytest -m slow

browser:
	@command -v chromium >/dev/null || [ "$$(id -u)" != 0 ] || \
		{ apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null; }

clean:
	rm -rf results logs .snakemake beyond readings
