# The documentation site: `make docs` builds it into site/ (`mkdocs build --strict`: a broken
# link or a missing page fails, and make test runs it); `mkdocs serve` previews it.
site_name: mlddpg
site_description: ML-DDPG (Munk, Kober, Babuska, CDC 2016), reproduced
docs_dir: docs
site_dir: site
strict: true
use_directory_urls: false
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
markdown_extensions:
  - toc:
      permalink: true
  - tables
  - admonition
  - pymdownx.superfences
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - The method: method.md
  - The benchmarks: plants.md
  - Results:
      - Summary: results/README.md
      - The report (make paper): results/report.md
      - Fidelity experiments: results/fidelity.md
      - Representation objectives: results/representation.md
      - Other benchmarks (Gymnasium): results/gym.md
      - Online: results/online.md
      - Fitted Q evaluation: results/fqe.md
      - Learners under each layer 1: results/modern.md
      - The redesign: results/redesign.md
      - Stage times: results/stage_times.md
      - Generated reports:
          - Controls: results/controls/report-30000/report.md
          - Controls at tau 1e-2: results/controls/tau-report-30000/report.md
          - Representation study: results/representation/report.md
          - Learners study: results/modern/report.md
          - Gymnasium study: results/gym/report.md
          - Online study: results/online/report.md
          - Online, other plants: results/online/plants/report.md
      - The previous run (96a8cec):
          - Summary: results/previous/README.md
          - Report: results/previous/report.md
          - Stage times: results/previous/stage_times.md
      - The run before it (631bf5d):
          - Summary: results/previous-631bf5d/README.md
          - Report: results/previous-631bf5d/report.md
          - Stage times: results/previous-631bf5d/stage_times.md
          - Controls: results/previous-631bf5d/controls/report-30000/report.md
          - Controls at tau 1e-2: results/previous-631bf5d/controls/tau-report-30000/report.md
          - Representation study: results/previous-631bf5d/representation/report.md
  - Your own task: your-task.md
  - Objectives: objectives.md
  - Online: online.md
  - Fitted Q evaluation: fqe.md
  - Pipeline and cluster: pipeline.md
  - Speed: speed.md
  - Reliability: reliability.md
  - Architecture: architecture.md
