# The documentation site: `make docs` builds it into build/site; `make test` builds it with
# --strict first, so a broken link, a page missing from the navigation or a docstring the API
# reference cannot render fails the tests.
site_name: turboshaft
site_description: Adaptive onboard model of a helicopter turboshaft engine, as a ROS 2 Jazzy node graph
docs_dir: docs
site_dir: build/site
strict: true
theme:
  name: material
  features: [navigation.sections, content.code.copy]
# the generated reports (reports/ at the repository's root) join the site as they are, not copied
hooks:
  - scripts/mkdocs_hooks.py
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
markdown_extensions:
  - tables
  - admonition
  - toc:
      permalink: true
  - pymdownx.superfences
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: null
            show_source: false
            show_root_heading: true
            members_order: source
            filters: ["!^_"]
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Estimating a recorded flight: guide/real-data.md
  - Looking at results: guide/results.md
  - User guide:
      - The engine and the helicopter: guide/engine.md
      - The host plant and scenarios: guide/plant.md
      - The adaptive model and its methods: guide/adaptive.md
      - The learning core: guide/learning.md
      - Real flight: guide/flights.md
      - Sensor faults: guide/sensor-faults.md
      - The node graph and the ROS tools: guide/ros.md
      - Envelope studies and scale-out: guide/studies.md
      - Reliability: guide/reliability.md
      - Every command: commands.md
      - Glossary: glossary.md
  - Reports:
      - Overview: reports.md
      - The paper reproduced: reports/paper_reproduction.md
      - Real flight: reports/flights.md
      - The information floor: reports/bound.md
      - Sensor faults: reports/faults.md
      - Model selection: reports/selection.md
      - The engine against the report: reports/engine/engine.md
      - Linear models: reports/linear.md
      - Linear models, the report's method: reports/linear_report_method.md
      - The envelope study: reports/study/study.md
  - Design notes:
      - Index: design/index.md
      - The adaptive loop: design/adaptive-loop.md
      - The tracking gain: design/tracking-gain.md
      - The change detector: design/change-detector.md
      - The day: design/day.md
      - The fuel match: design/fuel-match.md
      - The quasi-steady guard: design/quasi-steady.md
      - Sensor validation: design/sensor-validation.md
      - The compiled core: design/compiled-core.md
  - API reference:
      - Engine: api/engine.md
      - Plant and scenarios: api/plant.md
      - Adaptive model: api/adaptive.md
      - Estimators: api/estimation.md
      - Learning: api/learning.md
      - Sensor faults: api/sensor-faults.md
      - Recorded flights: api/recorded.md
      - Evaluation: api/evaluation.md
  - Development: development.md
  - Changelog: changelog.md
