"""gearlib.notebook.table: the tables the chapters show a reader (issue 27).

Issue 27 found raw data frames printed in the book: 6303.030303 rpm, 1.976862e-06 m beside µin, 473.0 µin,
three columns headed "at [rpm]", a header "3.5355e+06". These tests hold the formatter to what a reader needs:
labelled columns with their units, the digits asked for, the chapter's unit (a value in metres shown in µin),
no row numbers, and a clear error for a table a reader could not read.
"""

import re

import numpy as np
import pandas as pd
import pytest

from gearlib.notebook import column_header, table

MICROINCH = 0.0254e-6  # m


def cells(styled) -> tuple[list[str], list[list[str]]]:
    """(headers, rows of cell texts) of a table's HTML."""
    html = styled.to_html()
    headers = [re.sub(r"<[^>]+>", "", h).strip() for h in re.findall(r"<th[^>]*>(.*?)</th>", html, re.DOTALL)]
    rows = [[re.sub(r"<[^>]+>", "", c).strip() for c in re.findall(r"<td[^>]*>(.*?)</td>", row, re.DOTALL)]
            for row in re.findall(r"<tr>(.*?)</tr>", html.split("<tbody>")[1], re.DOTALL)]
    return headers, rows


@pytest.fixture
def frame():
    # the values issue 27 quotes from chapter 8's exercises
    return pd.DataFrame({"envelope_rpm": [6303.030303, np.nan], "te_peak_to_peak_m": [1.976862e-06, 3.438250e-07],
                         "envelope": [2.4567, 1.2], "relief": ["no relief", "143 µin linear"]}, index=[500.0, 1000.0])


def test_columns_are_labelled_with_units_in_the_chapters_unit(frame):
    styled = table(frame, {"relief": ("tip relief", None, None), "te_peak_to_peak_m": ("static TE p-p", "µin", 1, MICROINCH),
                           "envelope_rpm": ("envelope peak at", "rpm", 0), "envelope": ("envelope peak DF", "", 3)})
    headers, rows = cells(styled)
    assert headers == ["tip relief", "static TE p-p [µin]", "envelope peak at [rpm]", "envelope peak DF"]
    # 1.976862e-06 m = 77.829... µin; 6303.030303 rpm to the rpm; a missing peak reads as a dash
    assert rows == [["no relief", "77.8", "6303", "2.457"], ["143 µin linear", "13.5", "—", "1.200"]]


def test_the_index_is_shown_only_when_asked(frame):
    headers, rows = cells(table(frame, {"envelope": ("DF", None, 2)}))
    assert headers == ["DF"] and rows == [["2.46"], ["1.20"]]  # no row numbers
    headers, rows = cells(table(frame, {"envelope": ("DF", None, 2)}, index=("load", "lbf", 0)))
    assert headers == ["load [lbf]", "DF"] and [r[0] for r in rows] == ["500", "1000"]


def test_digits_may_be_a_format_spec_and_a_caption_heads_the_table(frame):
    styled = table(frame, {"te_peak_to_peak_m": ("TE", "m", ".3g")}, caption="Peak-to-peak static transmission error")
    assert cells(styled)[1] == [["1.98e-06"], ["3.44e-07"]]
    assert "<caption>Peak-to-peak static transmission error</caption>" in styled.to_html()


def test_a_table_a_reader_could_not_read_is_refused(frame):
    with pytest.raises(ValueError, match="same header"):
        table(frame, {"envelope_rpm": ("at", "rpm", 0), "envelope": ("at", "rpm", 0)})
    with pytest.raises(KeyError, match="not in the frame"):
        table(frame, {"up_rpm": ("swept up: peak at", "rpm", 0)})


def test_the_frame_is_left_as_it_was(frame):
    before = frame.copy()
    table(frame, {"te_peak_to_peak_m": ("TE", "µin", 0, MICROINCH)}, index=("load", "lbf", 0))
    pd.testing.assert_frame_equal(frame, before)


def test_column_header():
    assert column_header("speed", "rpm") == "speed [rpm]"
    assert column_header("dynamic factor", None) == column_header("dynamic factor", "") == "dynamic factor"


def test_branch_table_columns_name_every_column_of_the_branch_table():
    """gearlib.notebook.BRANCH_COLUMNS shows every column gearlib.study.branch_table documents; yes/no reads as words."""
    from gearlib.notebook import BRANCH_COLUMNS
    from gearlib.study import branch_table

    documented = re.findall(r"``(\w+)``", branch_table.__doc__.split("Returns")[1])
    assert set(documented) == set(BRANCH_COLUMNS)
    frame = pd.DataFrame([{"found_by": "seeded", "speed_min_rpm": 2045.3, "speed_max_rpm": 2960.0, "peak_dynamic_factor": 5.1949,
                           "peak_speed_rpm": 2960.0, "harmonic": 3, "back_side_contact": np.True_, "contact_losses": 2}])
    headers, rows = cells(table(frame, BRANCH_COLUMNS))
    assert rows == [["seeded", "2045", "2960", "5.19", "2960", "3", "yes", "2"]] and "from [rpm]" in headers


def printed_frames(source: str) -> list[str]:
    """The statements of a code cell that print a data frame as pandas prints it (``print(frame)``, ``.to_string()``)
    or show one raw as the cell's value (``frame.round(3)``, ``pd.DataFrame(...)``)."""
    import ast

    tree = ast.parse(source)
    found = [ast.unparse(node) for node in ast.walk(tree)
             if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and node.func.attr == "to_string"]
    for node in ast.walk(tree):
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "print":
            for arg in node.args:  # print(frame[[...]]), print(frame.assign(...)), print(frame.round(2)), print(pd.DataFrame(...))
                method = isinstance(arg, ast.Call) and isinstance(arg.func, ast.Attribute) and arg.func.attr in ("assign", "round", "DataFrame")
                on_numpy = method and isinstance(arg.func.value, ast.Name) and arg.func.value.id in ("np", "numpy")  # np.round(array)
                if isinstance(arg, ast.Subscript) and isinstance(arg.slice, ast.List) or (method and not on_numpy):
                    found.append(ast.unparse(node))
    last = tree.body[-1] if tree.body else None
    if isinstance(last, ast.Expr) and isinstance(last.value, ast.Call) and isinstance(last.value.func, ast.Attribute) \
            and last.value.func.attr in ("round", "DataFrame", "rename_axis", "pivot", "to_frame"):
        found.append(ast.unparse(last))
    return found


def test_printed_frames_finds_what_issue_27_found():
    assert printed_frames('print(ex2[["envelope", "up"]])') and printed_frames("print(ex4.round(3).to_string(index=False))")
    assert printed_frames('x = 1\nframe.pivot(index="a", columns="b").round(0)')
    assert not printed_frames('print(f"{x:.3f}")\nprint(np.round(speeds, 1))\ntable(frame, {"a": ("a", "rpm", 0)})')


def test_no_chapter_prints_a_raw_data_frame():
    """Issue 27: chapter 8's exercises printed raw frames (6303.030303, 1.976862e-06 m beside µin). No code cell of a
    chapter prints a frame or shows one unformatted; gearlib.notebook.table shows it."""
    import json
    from pathlib import Path

    found = []
    for path in sorted((Path(__file__).parents[1] / "notebooks").glob("*.ipynb")):
        for cell in json.loads(path.read_text(encoding="utf-8"))["cells"]:
            if cell["cell_type"] == "code":
                found += [f"{path.name} {cell['id']}: {statement[:100]}" for statement in printed_frames("".join(cell["source"]))]
    assert not found, "\n".join(found)


def test_numbers_are_right_aligned_and_texts_are_not(frame):
    html = table(frame, {"relief": ("tip relief", None, None), "envelope_rpm": ("peak at", "rpm", 0)}).to_html()
    blocks = re.findall(r"([^{}]+)\{([^}]*)\}", html.split("</style>")[0].split("<style", 1)[1].split(">", 1)[1])
    rules = {cell.strip(): rule for cells, rule in blocks for cell in cells.split(",")}
    number_cell = next(rule for cell, rule in rules.items() if cell.endswith("_row0_col1"))
    assert "text-align: right" in number_cell and "tabular-nums" in number_cell
    assert not any(cell.endswith("col0") for cell in rules), "a text column is aligned like numbers"
    assert re.search(r"th\.col_heading\.col1\s*\{\s*text-align: right", html), "a number column's header is not over its numbers"
    assert not re.search(r"th\.col_heading\.col0\s*\{", html)
