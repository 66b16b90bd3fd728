"""What a reader meets: the README's numbers come from docs/results/ (which
`make docs` copies from a run of `make all`), and nothing points outside the
repository."""
import re
import subprocess

import pandas as pd
import yaml
import pytest

from pqrep import artefacts
from pqrep.docs import END, START, verdict_table, write_readme

from workflow_helpers import ROOT

NUMBER = re.compile(r"\d[\d,]*(?:\.\d+)?")


def readme_verdicts():
    text = (ROOT / "README.md").read_text()
    assert text.count(START) == 1 and text.count(END) == 1
    return text.split(START, 1)[1].split(END, 1)[0]


def test_every_number_of_the_readme_s_verdict_table_is_in_docs_results():
    table = readme_verdicts()
    rows = [line for line in table.splitlines() if line.startswith("| ") and not line.startswith("| #")]
    assert len(rows) >= 6, "run `make all` then `make docs`"
    results = "\n".join(p.read_text() for p in sorted((ROOT / "docs" / "results").glob("*")) if p.is_file())
    for row in rows:
        cells = [c.strip() for c in row.strip("|").split("|")]
        for cell in cells[3:]:  # the measured figure, the reading counts, the decision
            for number in NUMBER.findall(cell):
                assert number in results, f"{number} (README: {cell[:60]}) is in no file of docs/results/"
    # and the table is the one docs/results/verdicts.md holds
    assert table.strip() == (ROOT / "docs" / "results" / "verdicts.md").read_text().strip()


def test_verdict_table_and_its_markers(tmp_path):
    claims = pd.DataFrame({"id": [1, 9], "claim": ["PQ learns most states", "noise"],
                           "verdict": ["partly", "holds"], "measured": ["PQ 43.9% (n=5)", "PQ 12%"]})
    readings = pd.DataFrame({"claim": [1], "readings": [576], "holds": [414], "partly": [162],
                             "decision that matters most": ["start (25% of the variance)"],
                             "why it holds under none": [float("nan")]})
    table = verdict_table(claims, readings)
    assert table.splitlines()[2] == ("| 1 | PQ learns most states | **partly** | PQ 43.9% (n=5) | "
                                     "414 of 576 readings (162 partly) | start (25% of the variance) |")
    assert table.splitlines()[3] == "| 9 | noise | **holds** | PQ 12% |  |  |"
    readings["holds"], readings["why it holds under none"] = 0, "at most 25% of the states"
    assert verdict_table(claims, readings).splitlines()[2].endswith(
        "| start (25% of the variance); none holds: at most 25% of the states |")
    readme = tmp_path / "README.md"
    readme.write_text(f"# x\n\n{START}\nold\n{END}\n\nafter\n")
    write_readme(readme, table)
    assert readme.read_text() == f"# x\n\n{START}\n{table}{END}\n\nafter\n"
    readme.write_text("# no markers\n")
    with pytest.raises(artefacts.ArtefactError, match="has no verdict markers"):
        write_readme(readme, table)


def test_nothing_points_outside_the_repository():
    files = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True).stdout.split()
    outside = re.compile(r"\.\./shared|SPEC\.md|ARCHITECTURE\.md")
    found = [f for f in files if f != "CHANGELOG.md" and (ROOT / f).is_file() and not f.endswith((".png", ".pdf"))
             and outside.search((ROOT / f).read_text(errors="replace"))]
    assert found in ([], ["tests/test_docs.py"])


def test_the_readme_is_a_guide_not_a_notebook():
    text = (ROOT / "README.md").read_text()
    assert len(text.splitlines()) <= 250
    assert not re.search(r"issue [0-9]+|last round|this round|previous commit|it was [0-9]", text, re.I)


def test_the_conda_environment_pins_what_pyproject_pins():
    """workflow/envs/pqrep.yaml (for `--sdm conda`) mirrors pyproject.toml's
    pins: a version changed in one must change in the other."""
    import tomllib
    pins = dict(d.split("==") for d in tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["dependencies"])
    env = yaml.safe_load((ROOT / "workflow" / "envs" / "pqrep.yaml").read_text())["dependencies"]
    conda = dict(d.split("=") for d in env if isinstance(d, str) and "=" in d)
    conda["matplotlib"] = conda.pop("matplotlib-base")
    assert conda.pop("python") == "3.11"
    assert conda and all(pins[name] == version for name, version in conda.items()), (conda, pins)
