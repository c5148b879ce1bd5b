site_name: neurogel
site_description: Mechanics of neurite growth, collapse and stalling (Recho, Jerusalem & Goriely)
docs_dir: docs
exclude_docs: |
  hooks/
theme:
  name: material
  font: false  # system fonts: the site loads nothing from the network
  features:
    - navigation.sections
    - content.code.copy
hooks:
  - docs/hooks/cli_reference.py
  - docs/hooks/mathjax_offline.py
validation:
  anchors: warn
markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.arithmatex:
      generic: true
  - pymdownx.superfences
  - pymdownx.snippets:
      base_path: !relative $config_dir
      check_paths: true
extra_javascript:
  - javascripts/mathjax.js
  - javascripts/mathjax/tex-mml-chtml.js  # copied from the docs extra by the mathjax hook
plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: numpy
            show_source: false
            members_order: source
            show_root_heading: true
            heading_level: 2
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - The model in brief: model.md
  - The state rule for every ordering of the loads: state-rule.md
  - "The whole neurite: routes, drugs, towing": whole-neurite.md
  - How-to guides:
      - Simulate a neurite: howto/simulate.md
      - Find the stall threshold: howto/stall-threshold.md
      - Build a phase diagram and resume it: howto/phase-diagram.md
      - Run a sweep on a Dask cluster: howto/dask.md
      - Apply drug treatments: howto/drugs.md
      - A towing experiment in pN and um/h: howto/towing.md
      - Run a protocol and fit time-lapse traces: howto/protocols.md
      - Propagate parameter uncertainty: howto/uncertainty.md
  - Examples: examples.md
  - Reproducing the paper: reproduce.md
  - Architecture: architecture.md
  - API reference:
      - Parameters and units: api/parameters.md
      - Results and statuses: api/results.md
      - Routes: api/routes.md
      - Closed forms: api/analytic.md
      - Time-stepping engine: api/engine.md
      - Axoplasm solvers: api/axoplasm.md
      - Sweeps and phase diagrams: api/sweep.md
      - Whole neurite, drugs, towing: api/neurite.md
      - Uncertainty and calibration: api/uq.md
      - Protocols and trace fits: api/protocols.md
      - Motor dynamics: api/motors.md
      - Explorer: api/explorer.md
      - Figures and report: api/figures.md
  - CLI reference: cli.md
  - "Guarantees: outputs, exit codes, limits, locks": guarantees.md
  - Errata: errata.md
  - Benchmarks: benchmarks.md
