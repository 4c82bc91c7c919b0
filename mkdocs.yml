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
# The pages in the order a newcomer reads them: tutorials, guides, reference, then the results.
# The earlier runs' pages are reached from results/archive.md, not from the navigation.
not_in_nav: |
  /results/previous/
  /results/previous-631bf5d/
  /results/representation/previous/
nav:
  - Home: index.md
  - Tutorials:
      - Getting started: getting-started.md
      - Your own task: your-task.md
  - Guides:
      - Objectives: objectives.md
      - Online: online.md
      - Fitted Q evaluation: fqe.md
      - Members: members.md
      - Tuning: tuning.md
      - Pipeline and cluster: pipeline.md
  - Reference:
      - The method: method.md
      - The plants: plants.md
      - Command line: cli.md
      - Architecture: architecture.md
      - Reliability: reliability.md
      - Speed: speed.md
  - Results:
      - Summary: results/README.md
      - The report (make paper): results/report.md
      - Stage times: results/stage_times.md
      - Controls: results/controls/report-30000/report.md
      - Controls at tau 1e-2: results/controls/tau-report-30000/report.md
      - Fidelity experiments:
          - Overview: results/fidelity.md
          - The decisive comparison: results/fidelity/normalisation/summary.md
          - The SB3 control: results/fidelity/sb3-control/summary.md
          - Ablations: results/fidelity/ablations/summary.md
          - Batch-norm placement: results/fidelity/ablations-bn/summary.md
          - Independent ERDs: results/fidelity/erds/summary.md
          - The octopus: results/fidelity/octopus/summary.md
          - The octopus's touches: results/fidelity/octopus/claims.md
          - The octopus's penalty support: results/fidelity/octopus/penalty-support.md
      - Representation objectives:
          - Overview: results/representation.md
          - Report: results/representation/report.md
      - Other benchmarks (Gymnasium):
          - Overview: results/gym.md
          - Report: results/gym/report.md
      - Online:
          - Overview: results/online.md
          - Report: results/online/report.md
          - Other plants: results/online/plants/report.md
      - Fitted Q evaluation:
          - Overview: results/fqe.md
          - Tables: results/fqe/summary.md
      - Learners under each layer 1:
          - Overview: results/modern.md
          - Report: results/modern/report.md
          - Stage times: results/modern/stage_times.md
      - The redesign: results/redesign.md
      - Archive of earlier runs: results/archive.md
