# Jupyter Book 1 configuration. The book is built from the repository root:
#   jupyter-book build . --toc book/_toc.yml -W --keep-going    (make book adds --all)
# The toc lives in book/; its paths are relative to the repository root.

title: "Dynamic Loading on Parallel Shaft Gears — a gearlib reproduction"
author: "the gearlib authors"
copyright: "2026"

only_build_toc_files: true
exclude_patterns:
  - .venv
  - .git
  - _build
  - _vendor
  - tests
  - gearlib
  - README.md
  - .pytest_cache
  - .hypothesis
  - "**.ipynb_checkpoints"

# Every build executes the notebooks (the committed notebooks have no outputs),
# which also saves the widget state that the static pages show.
execute:
  execute_notebooks: force
  timeout: 120            # seconds per cell
  allow_errors: false

bibtex_bibfiles:
  - book/references.bib

launch_buttons:
  thebe: false            # no live kernel from the static pages

repository:
  # The project names no public repository, so no address is set (none is made up).
  # A teacher who publishes a copy sets the copy's address here, e.g.
  #   url: "https://example.org/your/copy"
  # and book/_ext/repository_url.py then turns on the repository button of every page and
  # "Run it live" (book/live.md) tells readers to clone it; without one, that page says how to
  # run the notebooks from the copy the reader has (make lab).
  url: ""
  branch: main
html:
  # use_repository_button: set by book/_ext/repository_url.py (on when repository: url is set)
  use_issues_button: false
  use_edit_page_button: false

sphinx:
  local_extensions:       # puts book/_ext on sys.path; the extensions themselves are listed below
    report_bibstyle: book/_ext
  config:
    # Jupyter Book 1's default extensions, minus sphinx.ext.intersphinx (it can only
    # reach for the network) and sphinx_thebe (it needs a Binder server, and its
    # inline script, added twice, gives every page the error "Identifier
    # 'THEBE_JS_URL' has already been declared"), plus sphinxcontrib.bibtex for
    # the references and report_bibstyle (book/_ext, see local_extensions above).
    # The API reference (book/api.md) adds autodoc, napoleon (gearlib's docstrings
    # are numpydoc style) and viewcode (highlighted source pages, no network). They
    # are listed here, not under `sphinx: extra_extensions`: Jupyter Book 1 applies
    # extra_extensions to its default list, which this explicit list then replaces
    # (jupyter_book/config.py), so extra_extensions would be silently dropped.
    extensions:
      - sphinx_togglebutton
      - sphinx_copybutton
      - myst_nb
      - jupyter_book
      - sphinx_comments
      - sphinx_external_toc
      - sphinx_design
      - sphinx_book_theme
      - sphinxcontrib.bibtex
      - report_bibstyle
      - repository_url
      - no_sphinx_numbers   # book/_ext: numfig stays false (the captions carry the report's numbers)
      - package_constants   # book/_ext: a package documented from its __init__ keeps its rooms' constants and their docstrings
      - full_size_figures   # book/_ext: each image links to its file, to open full size on a phone (issue 27)
      - sphinx.ext.autodoc
      - sphinx.ext.napoleon
      - sphinx.ext.viewcode
    bibtex_default_style: report  # labels are the report's reference numbers
    numfig: false                 # captions carry the report's numbers (Figure III.7); Sphinx's own count (Fig. 25) would contradict them
    # API reference (book/api.md).
    napoleon_numpy_docstring: true
    napoleon_google_docstring: false     # numpydoc only: no stray "Args:" parsing
    napoleon_use_ivar: true              # Attributes sections as :ivar: fields, not a second
                                         # description of each dataclass field (duplicate-object warnings)
    autodoc_member_order: bysource       # the order of the source, which follows the report
    autodoc_typehints: description       # hints under Parameters/Returns, the signature stays readable
    autodoc_typehints_description_target: documented  # only fill in what the docstring names: no
                                         # second, type-only Parameters list after the numpydoc one
    autodoc_preserve_defaults: true      # defaults as written, np.radians(20.0), not np.float64(0.349...)
                                         # (not for a dataclass's generated __init__: no source)
    autodoc_default_options:             # a key turns its flag on whatever its value: list only
      members: true                      # those wanted (no undoc-members: only what gearlib
                                         # documents; no show-inheritance: "Bases: object" everywhere)
    # Offline HTML: the JavaScript is vendored from npm into _vendor/ (make vendor).
    # The folder must not be called _static: Jupyter Book would add every .js in it
    # to every page. book/_js holds the book's own script (committed).
    html_static_path: ["_vendor", "book/_js"]
    html_js_files:                # on every page
      - sidebar-toggles.js        # the sidebar buttons (see the file)
      - static-widgets.js         # the explorers' controls inactive in the static book (see the file)
      - print.js                  # printing: wide equations scaled to the column, hidden code cells open (see the file)
    html_css_files:               # on every page
      - book.css                  # wide equations, tables and code scroll, with a visible bar (see the file)
      - [print.css, {media: print}]   # printing a page: no sidebars, equations whole, solutions unfolded (see the file)
    mathjax_path: mathjax/tex-mml-chtml.js
    mathjax3_config:              # also $...$, as in JupyterLab, for LaTeX in widget labels
      tex:
        inlineMath: [["\\(", "\\)"], ["$", "$"]]
    nb_ipywidgets_js:             # loaded, in this order, on pages with widgets
      require-config.js: {}       # see the file
      require.js: {}
      embed-amd.js: {}
      ipywidgets-mathjax3.js: {defer: defer}   # see the file
