"""docs/cli.md, the command reference, is what the parser says (regenerate it with
``python -m nolds_sc.cli.reference`` after changing an option)."""
from __future__ import annotations

import argparse
from pathlib import Path

from nolds_sc.cli import build_parser
from nolds_sc.cli.reference import BEGIN, END, cli_reference

PAGE = Path(__file__).resolve().parents[1] / "docs" / "cli.md"


def test_the_page_is_the_parser():
    page = PAGE.read_text(encoding="utf-8")
    generated = page[page.index(BEGIN): page.index(END) + len(END) + 1]
    assert generated == cli_reference(), \
        "docs/cli.md is out of date: run `python -m nolds_sc.cli.reference`"


def test_every_subcommand_and_option_is_on_the_page():
    # independent of the generator: the parser's own names, looked up in the page's text
    page = PAGE.read_text(encoding="utf-8")
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    for name, p in sub.choices.items():
        head = f"## nolds-sc {name}\n"
        assert head in page, name
        section = page[page.index(head) + len(head):].split("\n## ")[0]
        for a in p._actions:
            if a.help == argparse.SUPPRESS:  # a deprecated alias (docs/units.md lists them)
                continue
            for opt in a.option_strings:
                if opt not in ("-h", "--help"):
                    assert f"{opt} " in section or f"{opt}<" in section or f"{opt}," in section, \
                        (name, opt)


def test_the_page_is_in_the_site_navigation():
    mkdocs = (PAGE.parents[1] / "mkdocs.yml").read_text(encoding="utf-8")
    assert "cli.md" in mkdocs
