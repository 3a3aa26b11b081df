# The docs site: `bash scripts/docs.sh` generates the env pages (scripts/env_pages.py) and the CLI
# reference (Typer's `typer ... utils docs`), then builds with `mkdocs build --strict` into site/.
site_name: mvc-transfer
site_description: Gymnasium and dm_control envs with settable physics, the MVC agent, and a transfer benchmark.
docs_dir: docs
site_dir: site
strict: true
use_directory_urls: false
theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - search.highlight
  palette:
    - scheme: default
      primary: indigo
plugins:
  - search
hooks:
  - scripts/mkdocs_hooks.py
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
not_in_nav: |
  /experiments/*
  /data/**
markdown_extensions:
  - admonition
  - attr_list
  - md_in_html
  - tables
  - toc:
      permalink: true
  - pymdownx.details
  - pymdownx.superfences
  - pymdownx.highlight
extra_css:
  - assets/extra.css
nav:
  - Getting started: index.md
  - Guide:
      - Physics parameters: guide/physics.md
      - dm_control ids: guide/dmc.md
      - Wrappers and challenges: guide/wrappers.md
      - Vector and batched envs: guide/vector.md
      - Suites and splits: guide/suites.md
      - The MVC agent: guide/agent.md
  - Environments:
      - envs/index.md
  - Benchmarking: BENCHMARKING.md
  - CLI reference: cli.md
  - Results: RESULTS.md
  - Experiments: experiments/index.md
  - Contributing: guide/layout.md
