"""The repository's address, when the publisher sets one in ``_config.yml``, and gearlib's version, in the book's text.

``repository: url`` (and ``branch``) of ``_config.yml`` reach Sphinx as the theme options
``repository_url`` and ``repository_branch`` (Jupyter Book 1).  The project itself has no address
to give, so none is set: a teacher who publishes a copy sets the copy's address there.  This
extension then

* turns the repository button at the top of every page on only when an address is set (Jupyter
  Book 1 refuses ``use_repository_button`` without one, so ``_config.yml`` does not set it);
* keeps, in a page's source, the block between ``<!-- with-repository -->`` and
  ``<!-- without-repository -->`` when an address is set, and the block from there to
  ``<!-- end-repository -->`` when none is, before the page is parsed ("Run it live",
  book/live.md: clone from the address, or run ``make lab`` in the copy the reader has);
* writes the address wherever a page says ``{{ repository_url }}`` (or ``{{ repository_branch }}``),
  also inside code blocks, where MyST's own substitutions do not reach, and gearlib's version
  (``gearlib.__version__``) wherever it says ``{{ gearlib_version }}``.

No address is ever made up: a placeholder for the address outside the kept block, with no
address set, is an error naming the page.
"""

import re

WITH, WITHOUT, END = "<!-- with-repository -->", "<!-- without-repository -->", "<!-- end-repository -->"
BLOCK = re.compile(re.escape(WITH) + r"(.*?)" + re.escape(WITHOUT) + r"(.*?)" + re.escape(END), re.DOTALL)


def repository(config) -> dict:
    """The address and branch set in ``_config.yml`` (empty strings where none is set)."""
    options = config.html_theme_options or {}
    url = str(options.get("repository_url") or "").strip()
    return {"repository_url": url, "repository_branch": str(options.get("repository_branch") or "main") if url else ""}


def fill(text: str, values: dict, version: str, docname: str = "?") -> str:
    """``text`` with the repository blocks chosen and the placeholders written (see the module's docstring)."""
    with_url = bool(values["repository_url"])
    text = BLOCK.sub(lambda m: m.group(1) if with_url else m.group(2), text)
    if not with_url and "{{ repository_" in text:
        raise ValueError(f"{docname}: names the repository's address, but _config.yml sets none (repository: url); "
                         f"put it between {WITH} and {WITHOUT}, with a text for a book without an address after it")
    for name, value in values.items():
        text = text.replace("{{ " + name + " }}", value)
    return text.replace("{{ gearlib_version }}", version)


def _turn_on_button(app, config):
    options = dict(config.html_theme_options or {})
    options["use_repository_button"] = bool(repository(config)["repository_url"])
    config.html_theme_options = options


def _fill(app, docname, source):
    import gearlib

    source[0] = fill(source[0], repository(app.config), gearlib.__version__, docname)


def setup(app):
    app.connect("config-inited", _turn_on_button)
    app.connect("source-read", _fill)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
