"""Run the code blocks of docs/tutorials/simulator.md (short durations) in order."""
import os
import re

import pytest

DOC = os.path.join(os.path.dirname(__file__), "..", "..", "docs", "tutorials", "simulator.md")


def test_tutorial_code_runs(tmp_path, monkeypatch, capsys):
    text = open(DOC).read()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert len(blocks) >= 5
    import shutil

    # the blocks write their files in a scratch directory; the last one reads a shipped record
    (tmp_path / "data").mkdir()
    shutil.copy(os.path.join(os.path.dirname(DOC), "..", "..", "data", "sim_steel_w25.csv"),
                tmp_path / "data")
    monkeypatch.chdir(tmp_path)
    ns = {}
    for i, block in enumerate(blocks):
        try:
            exec(compile(block, f"simulator.md block {i}", "exec"), ns)
        except Exception as exc:  # pragma: no cover - the message says which block failed
            pytest.fail(f"tutorial block {i} failed: {exc!r}\n{block}")
