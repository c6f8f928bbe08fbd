"""The README's front door works as written: its Python snippet runs (exactly the text of the
README, imports included), its Quickstart holds the two commands, and its command-line example
prints what the README shows."""
from __future__ import annotations

import re
from pathlib import Path

import matplotlib.figure
import pytest

from thermobearing.cli import COMMANDS, main

from datafiles import need

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text(encoding="utf-8")


def _blocks(lang: str) -> list[str]:
    return re.findall(rf"^```{lang}\n(.*?)^```", README, flags=re.M | re.S)


def test_readme_python_snippet_runs_as_written(tmp_path, monkeypatch, capsys):
    [snippet] = _blocks("python")
    assert snippet.lstrip().startswith("from thermobearing import")
    monkeypatch.chdir(tmp_path)
    scope: dict = {}
    exec(compile(snippet, "README.md", "exec"), scope)
    out = capsys.readouterr().out.splitlines()
    # what the snippet says it shows: a backward spin at 600 K, the frequencies, the right verdict. An inner
    # defect: at 600 K the energy-free prescribed spin leaves the ring rattling in the clearance and an
    # outer defect does not reach the pedestal as a comb (docs/model.rst §10).
    assert re.fullmatch(r"outer ring -7\d\.\d rpm, f_I = 20\d\.\d\d Hz", out[0]), out[0]
    assert out[1] == "BPFO 108.56 Hz, BPFI 163.99 Hz, BDF 142.74 Hz"
    assert out[2].startswith("inner | inner: ")
    assert isinstance(scope["fig"], matplotlib.figure.Figure) and scope["d"].verdict == "inner"
    assert (tmp_path / "inner600.nc").is_file()


def test_readme_quickstart_is_the_two_commands():
    quick = README.split("## Quickstart", 1)[1]
    first = re.search(r"```bash\n(.*?)```", quick, re.S).group(1)
    lines = [ln.split("#")[0].strip() for ln in first.strip().splitlines()]
    assert lines == ["pip install -e . && thermobearing reproduce", 'pip install -e ".[test]" && python -m pytest -q']
    assert "../shared" not in README  # a stranger's clone has no ../shared


def test_readme_command_line_example(capsys):
    path = need("cwru/130.mat")
    shown = re.search(r"\$ thermobearing diagnose .*\n(.*)\n(.*)\n(.*)\n", README)
    assert main(["diagnose", str(path)]) == 0
    out = capsys.readouterr().out.splitlines()
    verdict_shown = shown.group(1).split(": ", 1)[1].split(", 2x")[0]
    assert out[0].split(": ", 1)[1].startswith(verdict_shown)
    assert out[1].startswith(shown.group(2)) and out[2] == shown.group(3)


@pytest.mark.parametrize("command", COMMANDS)
def test_readme_names_every_command(command):
    assert f"`thermobearing {command}" in README


def test_readme_links_every_howto():
    howtos = sorted(p.name for p in (ROOT / "docs" / "howto").glob("*.rst") if p.name != "index.rst")
    assert len(howtos) >= 10
    for name in howtos:
        assert f"(docs/howto/{name})" in README, name
