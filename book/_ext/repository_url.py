"""The repository's address, set once in ``_config.yml``, in the book's text.

``repository: url`` (and ``branch``) of ``_config.yml`` give every page its
repository button (Jupyter Book 1 passes them to the theme as
``repository_url`` and ``repository_branch``).  This extension writes the same
address wherever a page's source says ``{{ repository_url }}`` (or
``{{ repository_branch }}``), before the page is parsed, so also inside code
blocks, where MyST's own substitutions do not reach.  "Run it live"
(book/live.md) uses it to say where to clone from; a teacher who publishes a
copy changes the one line in ``_config.yml``.
"""

PLACEHOLDERS = ("repository_url", "repository_branch")


def _values(config) -> dict:
    options = config.html_theme_options or {}
    url = options.get("repository_url") or ""
    if not url:
        raise ValueError("_config.yml: repository: url is empty; book/live.md tells readers to clone it, so set it to the repository's address")
    return {"repository_url": url, "repository_branch": options.get("repository_branch") or "main"}


def _fill(app, docname, source):
    values = _values(app.config)
    text = source[0]
    for name in PLACEHOLDERS:
        text = text.replace("{{ " + name + " }}", values[name])
    source[0] = text


def setup(app):
    app.connect("source-read", _fill)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
