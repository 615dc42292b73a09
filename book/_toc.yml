# Table of contents of the book (Jupyter Book 1, sphinx-external-toc).
# Paths are relative to the repository root, where the book is built:
#   jupyter-book build . --toc book/_toc.yml
format: jb-book
root: book/intro
chapters:
  - file: book/live
  - file: notebooks/01_geometry
  - file: notebooks/02_stiffness
  - file: notebooks/03_lubrication
  - file: notebooks/04_dynamics
  - file: notebooks/05_parametric_study
  - file: notebooks/06_comparison
  - file: notebooks/07_discussion
  - file: notebooks/08_quiet_gears
  - file: book/figures
  - file: book/players
  - file: book/notation
  - file: book/glossary
  - file: book/errata
  - file: book/bibliography
  - file: book/api
  - file: book/changelog
  - file: book/license
