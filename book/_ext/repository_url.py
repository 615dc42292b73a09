"""The repository's address, set once in ``_config.yml``, in the book's text.

``repository: url`` of ``_config.yml`` gives every page its repository
button (Jupyter Book 1 passes it to the theme as ``repository_url``).  This
extension makes the same address a MyST substitution, ``{{ repository_url }}``,
so that "Run it live" (book/live.md) tells readers where to clone from, and a
teacher who publishes a copy changes one line.  The branch is
``{{ repository_branch }}``.
"""


def _substitute(app, config):
    options = config.html_theme_options or {}
    url = options.get("repository_url") or ""
    if not url:
        raise ValueError("_config.yml: repository: url is empty; book/live.md tells readers to clone it, so set it to the repository's address")
    substitutions = dict(getattr(config, "myst_substitutions", {}) or {})
    substitutions.setdefault("repository_url", url)
    substitutions.setdefault("repository_branch", options.get("repository_branch") or "main")
    config.myst_substitutions = substitutions


def setup(app):
    app.connect("config-inited", _substitute)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
