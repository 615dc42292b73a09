"""Sphinx extension: every image of the book opens full size on a tap (issue 27).

At a phone's width (390 px) a figure is scaled to the column, about half its size, and its
text shrinks to about 4 px.  Each image (a cell's figure, a glued figure, an image of a page)
is therefore a link to the image file itself, which the browser shows full size and lets the
reader zoom; it is a file of the build, so the link works offline.  Sphinx links an image to
its file only when it is scaled (``html_scaled_image_link``); images already inside a link
(those, or an image given a ``:target:``) keep their own.

The link is written around the ``<img>`` by the HTML translator, where the builder has copied
the image into ``_images/`` and knows its address (the same one the ``<img>`` gets).  The
players (matplotlib's animation, raw HTML) and the explorers' pictures (widget state) are not
images of the document and are left alone.
"""

import posixpath
from html import escape
from urllib.parse import quote

from docutils import nodes

LINK_CLASS = "full-size-image"
"""Class of the link around each image (book/_js/book.css gives it a zoom-in cursor)."""


def _image_file(translator, node):
    """The address of the image's file in the built page, or None (a data: URI, an image not copied)."""
    uri = node.get("uri", "")
    if uri.startswith("data:") or uri not in translator.builder.images:
        return None
    return posixpath.join(translator.builder.imgpath, quote(translator.builder.images[uri]))


def visit_image(translator, node):
    href = None if isinstance(node.parent, nodes.reference) else _image_file(translator, node)
    node["full_size_link"] = href is not None  # read back by depart_image
    if href is not None:
        translator.body.append(
            f'<a class="reference internal image-reference {LINK_CLASS}" href="{escape(href)}" '
            'title="Open the image full size">')
    type(translator).visit_image(translator, node)  # the translator's own (the builder's theme's) visit


def depart_image(translator, node):
    type(translator).depart_image(translator, node)
    if node.get("full_size_link"):
        translator.body.append("</a>")


def setup(app):
    handlers = (visit_image, depart_image)
    app.add_node(nodes.image, override=True, html=handlers)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
