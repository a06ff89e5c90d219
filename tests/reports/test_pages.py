"""Writing reports: the format from the suffix, safe page names, atomic writes that
spare inputs and clear stale plots, and check's index of several robots beside its
pages (links parsed back from the HTML) or one stream on stdout."""

from __future__ import annotations

import re
from types import SimpleNamespace

import pytest

from robodyn.checks.options import CheckOptions
from robodyn.errors import InputError
from robodyn.findings import FileResult, Finding, Severity
from robodyn.reports import pages as P
from robodyn.reports.record import RobotReport


def _report(path: str, name: str, *severities: Severity) -> RobotReport:
    findings = [Finding(path, "D010", s, None, "drift") for s in severities]
    return RobotReport(FileResult(path, findings, {}, SimpleNamespace(name=name, notes=[])),
                       CheckOptions(), command="robodyn check")


@pytest.mark.parametrize(("output", "fmt"), [("a.html", "html"), ("A.HTM", "html"),
                                             ("out/a.md", "md"), ("a.Markdown", "md")])
def test_format_from_the_suffix(output, fmt):
    """.html and .htm are HTML, .md and .markdown Markdown, whatever their case."""
    assert P.format_of(output) == fmt


def test_another_suffix_is_refused():
    """A .txt report is an input error naming the file and saying what to name it."""
    with pytest.raises(InputError) as caught:
        P.format_of("report.txt")
    assert caught.value.message == "report.txt: a report is .html or .md"
    assert "FILE.html or FILE.md" in (caught.value.hint or "")


def test_safe_stem_keeps_file_name_characters_only():
    """Runs of other characters become one '_', leading/trailing dots and '_' go, an
    empty result is 'robot', and a stem is at most 80 characters."""
    assert P.safe_stem("my arm <v2>") == "my_arm_v2"
    assert P.safe_stem("..hidden.") == "hidden"
    assert P.safe_stem("../..") == "robot"
    assert P.safe_stem("ok-1.2_x") == "ok-1.2_x"
    assert P.safe_stem("a" * 200) == "a" * 80


def test_write_files_clears_stale_plots_but_spares_others(tmp_path):
    """The page and its plots are written; SVGs the page no longer has are removed, other
    files and SVGs that are inputs stay."""
    folder = tmp_path / "arm-plots"
    folder.mkdir()
    for name in ("old.svg", "notes.txt", "kept.svg"):
        (folder / name).write_text("mine")
    P.write_files(tmp_path, {"arm-plots/energy.svg": "<svg/>", "arm.md": "page"},
                  [str(folder / "kept.svg")])
    assert (tmp_path / "arm.md").read_text() == "page"
    assert sorted(p.name for p in folder.iterdir()) == ["energy.svg", "kept.svg", "notes.txt"]


def test_write_files_never_replaces_an_input(tmp_path):
    """A page named like an input is refused before anything is written."""
    source = tmp_path / "arm.md"
    source.write_text("the user's")
    with pytest.raises(InputError):
        P.write_files(tmp_path, {"plots/a.svg": "<svg/>", "arm.md": "page"}, [str(source)])
    assert source.read_text() == "the user's" and not (tmp_path / "plots").exists()


def test_one_robot_is_written_to_the_output(tmp_path):
    """One report and a file: its page is the file, nothing is printed."""
    out = tmp_path / "one.md"
    assert P.check_pages([_report("a.urdf", "a")], str(out), "md", "c", "error", 0) is None
    assert out.read_text().startswith("# robodyn report: a")


def test_several_robots_get_an_index_linking_unique_pages(tmp_path):
    """Three files named alike (whatever their case) and one named like the index: each
    page gets its own name, numbered in turn; the index links them in order, every page
    is written beside it."""
    reports = [_report("x/arm.urdf", "one"), _report("y/arm.urdf", "two", Severity.ERROR),
               _report("index.urdf", "three"), _report("z/ARM.urdf", "four")]
    index = tmp_path / "index.html"
    assert P.check_pages(reports, str(index), "html", "robodyn check", "error", 1) is None
    links = re.findall(r'href="([^"#]+\.html)"', index.read_text())
    assert links == ["arm.html", "arm-2.html", "index-2.html", "ARM-3.html"]
    for link, name in zip(links, ("one", "two", "three", "four"), strict=True):
        assert f"<title>robodyn report: {name}</title>" in (tmp_path / link).read_text()


def test_a_foreign_file_is_not_replaced_by_a_page(tmp_path):
    """A file where a page would go that robodyn did not write is refused, naming it; a
    page of an earlier run is replaced."""
    (tmp_path / "arm.md").write_text("# my notes\n")
    reports = [_report("arm.urdf", "arm"), _report("leg.urdf", "leg")]
    with pytest.raises(InputError, match=r"arm\.md exists and is not a robodyn report"):
        P.check_pages(reports, str(tmp_path / "all.md"), "md", "c", "error", 0)
    assert (tmp_path / "arm.md").read_text() == "# my notes\n"
    (tmp_path / "arm.md").write_text("# robodyn report: old\n")
    P.check_pages(reports, str(tmp_path / "all.md"), "md", "c", "error", 0)
    assert (tmp_path / "arm.md").read_text().startswith("# robodyn report: arm")


def test_several_robots_on_stdout_are_one_text():
    """No output file: Markdown is the index then each report, separated by rules, its
    links anchors; HTML one page whose index links each report's anchor."""
    reports = [_report("a.urdf", "a"), _report("b.urdf", "b")]
    text = P.check_pages(reports, None, "md", "c", "error", 0)
    assert text is not None
    parts = text.split("\n---\n\n")
    assert len(parts) == 3 and parts[0].startswith("# robodyn check")
    assert parts[1].startswith("## robodyn report: a") and parts[2].startswith(
        "## robodyn report: b")
    html = P.check_pages(reports, "-", "html", "c", "error", 0)
    assert html is not None and html.count("<html") == 1
    for anchor in ("robot1", "robot2"):
        assert f'href="#{anchor}"' in html and f'id="{anchor}' in html


def test_page_names_of_the_files_are_the_pages_check_writes(tmp_path):
    """`page_names` of the robot files gives the names `check_pages` writes (the same
    stems, numbered when two files share one), so a refusal before the work refuses
    exactly the page that would replace a foreign file."""
    from robodyn.reports.pages import page_names, refuse_foreign_pages

    paths = [str(tmp_path / "a" / "arm.urdf"), str(tmp_path / "b" / "arm.urdf"),
             str(tmp_path / "index.urdf")]
    assert page_names(paths, "index.html", "html") == ["arm.html", "arm-2.html",
                                                       "index-2.html"]
    (tmp_path / "arm-2.html").write_text("mine")
    with pytest.raises(InputError, match=re.escape("arm-2.html exists and is not a robodyn")):
        refuse_foreign_pages(paths, str(tmp_path / "index.html"), "html")
    refuse_foreign_pages(paths[:1], str(tmp_path / "index.html"), "html")  # one: no pages
    refuse_foreign_pages(paths, "-", "html")  # stdout: no pages
