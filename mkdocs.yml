# Documentation site: `pip install '.[docs]' && mkdocs build --strict` (CI builds it the same way;
# any warning fails the build). Pages are the Markdown files under docs/; the API reference is
# generated from the docstrings by mkdocstrings (numpy style).
site_name: nolds-sc
site_description: Nonlinear time-series analysis with honest uncertainty, and a flexible slider-crank simulator
docs_dir: docs
site_dir: site
strict: true
# the tables reproduce.py writes are included into reproduction.md, not pages of their own
exclude_docs: |
  reproduction/table_*.md
  *.jsonl
theme:
  name: material
  font: false          # no web fonts: the site works offline
  features:
    - navigation.sections
    - content.code.copy
plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            members_order: source
            heading_level: 2
            show_signature_annotations: true
            separate_signature: true
            filters: ["!^_"]
markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences
  - pymdownx.snippets:        # the reproduction page includes the tables reproduce.py writes
      base_path: [docs/reproduction]
      check_paths: true
nav:
  - Home: index.md
  - Quickstart: tutorials/quickstart.md
  - Units: units.md
  - Command line: cli.md
  - Tutorials:
      - Choosing the embedding: tutorials/choosing-the-embedding.md
      - Exponents and surrogates: tutorials/exponents-and-surrogates.md
      - Spectra, sections, plots and the report: tutorials/views-and-report.md
      - The simulator: tutorials/simulator.md
      - Many files and parameter sweeps: tutorials/batch-and-sweeps.md
      - Correlation dimension: tutorials/correlation-dimension.md
      - 0-1 test, entropies, Hurst and DFA: tutorials/chaos-test-entropy-fluctuation.md
      - Recurrence plots and noise reduction: tutorials/recurrence-and-denoising.md
  - Reproducing the paper: reproduction.md
  - Validation on published systems: validation.md
  - Published values the tests use: references.md
  - Performance: performance.md
  - API reference:
      - nolds_sc: api/nolds_sc.md
      - sim: api/sim.md
