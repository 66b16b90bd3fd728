# The software of the workflow's script: rules, for `snakemake --sdm conda`:
# the pins of pyproject.toml (a test keeps the two equal).  pqrep itself is
# not installed here: every job imports it from the checkout (the Snakefile
# puts src/ first on PYTHONPATH).  Not built by this project's tests (their
# machines reach no conda channel); the README's .venv is what is tested.
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python=3.11
  - numpy=2.4.6
  - numba=0.68.1
  - llvmlite=0.50.0
  - pandas=3.1.2
  - matplotlib-base=3.11.2
  - pillow=13.0.0
  - scipy=1.17.1
  - pyyaml=6.0.4
  - jsonschema=4.26.0
  - altair=6.3.0
  - vl-convert-python=1.9.0.post1
