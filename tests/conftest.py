"""Fixtures and options shared by every test; the session-wide ones (the hostile robot and
its reports, a browser) are made once per run."""

from __future__ import annotations

import os
import tempfile

# One BLAS thread in every test process, as robodyn's console script runs (cli.main): the
# suite's two pytest-xdist workers fill both cores, and OpenBLAS's idle threads spin on
# them. Set before numpy is imported here, and inherited by the workers and by every
# robodyn process a test starts; a test that wants more threads says so.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np
import pytest

from robodyn.description.samples import samples_dir

import support_plots
from support import EVIL_JOINT, EVIL_LINK, corpus_dir


def pytest_configure(config):  # type: ignore[no-untyped-def]
    """Report plots drawn once per distinct input per process (support_plots), unless
    ROBODYN_FRESH_PLOTS=1 asks for every drawing."""
    if os.environ.get("ROBODYN_FRESH_PLOTS") != "1":
        support_plots.install()


@pytest.hookimpl(tryfirst=True)
def pytest_runtest_setup(item):  # type: ignore[no-untyped-def]
    """Before any fixture of the test: whether its plots may come from the memo — not
    under tests/render/ (the drawings' own tests, which patch the renderer) nor for a
    test marked fresh_plots."""
    support_plots.active = not (item.nodeid.startswith("tests/render/")
                                or item.get_closest_marker("fresh_plots") is not None)


def pytest_addoption(parser):  # type: ignore[no-untyped-def]
    parser.addoption("--regenerate", action="store_true",
                     help="Rewrite golden files (README examples, reports) from current output.")


#: Session fixtures of this file costly enough that their tests share one pytest-xdist
#: worker, so each is made once per run rather than once per worker (`--dist loadgroup`).
GROUPED = ("corpus_report", "corpus_meshes", "hostile_reports")


def _shares_a_module_fixture(item) -> bool:  # type: ignore[no-untyped-def]
    """Whether the test uses a fixture of its own module that outlives one test (module-
    or session-scoped, e.g. a simulated run and its reports)."""
    definitions = getattr(getattr(item, "_fixtureinfo", None), "name2fixturedefs", {})
    module = getattr(getattr(item, "module", None), "__name__", None)
    return any(d.scope != "function" and d.func.__module__ == module
               for defs in definitions.values() for d in defs)


def pytest_collection_modifyitems(items):  # type: ignore[no-untyped-def]
    """One xdist group per costly shared fixture: the tests of a module that shares a
    fixture among its tests run on one worker, and every module using one of GROUPED
    joins that fixture's group (so a module using both makes each once)."""
    shared: dict[str, str] = {}
    for item in items:
        for name in GROUPED:
            if name in item.fixturenames:
                shared.setdefault(item.nodeid.split("::")[0], name)
    for item in items:
        path = item.nodeid.split("::")[0]
        if any(name in item.fixturenames for name in GROUPED) or _shares_a_module_fixture(
                item):
            item.add_marker(pytest.mark.xdist_group(shared.get(path, path)))
    # the modules of the longest single tests first (slow-marked, end-to-end): xdist hands
    # out the groups (largest first), then the other tests in this order, so a worker no
    # longer idles at the end while the other runs an end-to-end test of 15 s that came
    # last; whole modules move, so a module-scoped fixture is still made once
    long = {_module(item) for item in items if item.get_closest_marker("slow") is not None
            or item.nodeid.startswith("tests/e2e/")}
    items.sort(key=lambda item: _module(item) not in long)


def _module(item) -> str:  # type: ignore[no-untyped-def]
    """The test's module, as its node id names it."""
    return item.nodeid.split("::")[0]


@pytest.fixture
def regenerate(request) -> bool:  # type: ignore[no-untyped-def]
    """Whether to rewrite golden files instead of comparing with them."""
    return bool(request.config.getoption("--regenerate"))


@pytest.fixture
def rng() -> np.random.Generator:
    """A seeded generator: every random state in the tests is reproducible."""
    return np.random.default_rng(20261212)


@pytest.fixture(scope="session")
def _folders(tmp_path_factory):  # type: ignore[no-untyped-def]
    """Where the tests that do not ask for `tmp_path` get their empty folders."""
    return tmp_path_factory.mktemp("elsewhere")


@pytest.fixture(autouse=True)
def elsewhere(request, monkeypatch, _folders):  # type: ignore[no-untyped-def]
    """Each test runs in its own empty folder: nothing it (or MuJoCo's log) writes lands
    in the source tree, and no pyproject.toml of the checkout configures check. A test
    that asks for `tmp_path` runs in it; the others in a folder of their own made by
    `tempfile.mkdtemp` (pytest's numbered `tmp_path` costs ~0.9 ms a test more)."""
    if "tmp_path" in request.fixturenames:
        monkeypatch.chdir(request.getfixturevalue("tmp_path"))
    else:
        monkeypatch.chdir(tempfile.mkdtemp(dir=_folders))


@pytest.fixture(scope="session")
def corpus_files() -> list[str]:
    """The example-robot-data URDFs (a test dependency), as check finds them, found once."""
    from robodyn.checks.runner import find_urdfs

    files = find_urdfs([str(corpus_dir())])
    if len(files) < 60:
        pytest.fail(f"example-robot-data is a test dependency; {corpus_dir()} holds "
                    f"{len(files)} URDFs, not ~69")
    return files


@pytest.fixture(scope="session")
def corpus_report(corpus_files):  # type: ignore[no-untyped-def]
    """One check run over the whole corpus, default options, shared by every test that
    judges the corpus (checking it takes tens of seconds)."""
    from robodyn.checks.options import CheckOptions
    from robodyn.checks.runner import check_paths

    return check_paths(corpus_files, CheckOptions())


@pytest.fixture(scope="session")
def corpus_meshes() -> dict:  # type: ignore[type-arg]
    """Every STL, OBJ and COLLADA file of the corpus → (its bytes, the triangles robodyn's
    own reader gives), read once; read-only, so no test can change another's input."""
    from robodyn.description.meshes.readers import read_triangles
    from robodyn.description.meshes.surface import FORMATS

    meshes = {}
    for path in sorted(corpus_dir().parent.rglob("*")):
        if path.suffix.lower() in (".stl", ".obj", ".dae"):
            data = path.read_bytes()
            triangles = read_triangles(data, FORMATS[path.suffix.lower()])
            triangles.setflags(write=False)
            meshes[path] = (data, triangles)
    return meshes


@pytest.fixture(scope="session")
def corpus_trimeshes(corpus_meshes) -> dict:  # type: ignore[type-arg]
    """Every corpus mesh as trimesh builds it from robodyn's triangles (corners joined by
    position, as robodyn joins them), built once for the tests that ask trimesh about
    the corpus's surfaces (watertight, a volume, ray casts)."""
    import trimesh  # a test dependency: missing, the comparisons fail rather than skip

    made = {}
    for path, (_, triangles) in corpus_meshes.items():
        corners = triangles.reshape(-1, 3)
        made[path] = trimesh.Trimesh(corners, np.arange(len(corners)).reshape(-1, 3))
    return made


def _xml(text: str) -> str:
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;").replace(
        '"', "&quot;")


@pytest.fixture(scope="session")
def hostile(tmp_path_factory):  # type: ignore[no-untyped-def]
    """ir6 with a link named <script>alert(1)</script>, a joint named with mathtext, markup
    and a comment end, a mass in grams on that link, and a trajectory for it."""
    folder = tmp_path_factory.mktemp("hostile")
    text = (samples_dir() / "ir6.urdf").read_text()
    text = text.replace('"forearm_link"', f'"{_xml(EVIL_LINK)}"')
    text = text.replace('<joint name="elbow"', f'<joint name="{_xml(EVIL_JOINT)}"')
    text = text.replace('<mass value="2.3"/>', '<mass value="2300"/>')
    urdf = folder / "hostile.urdf"
    urdf.write_text(text)
    names = ["shoulder_pan", "shoulder_lift", EVIL_JOINT, "wrist_1", "wrist_2", "wrist_3"]
    t = np.linspace(0.0, 2.0, 401)
    rows = [",".join(f"{v:.17g}" for v in [time, *(0.5 * np.sin((i + 1) * time)
                                                    for i in range(6))]) for time in t]
    trajectory = folder / "run.csv"
    trajectory.write_text("t," + ",".join(f"q_{n}" for n in names) + "\n" + "\n".join(rows))
    return urdf, trajectory


@pytest.fixture(scope="session")
def hostile_reports(hostile, tmp_path_factory):  # type: ignore[no-untyped-def]
    """The hostile robot's report with a payload and its trajectory, as HTML and as
    Markdown (with its plot folder)."""
    from robodyn.model import Payload
    from robodyn.reports.pages import write_report
    from robodyn.reports.robot_report import report

    urdf, trajectory = hostile
    folder = tmp_path_factory.mktemp("reports")
    made = report(str(urdf), trajectory=str(trajectory),
                  payload=Payload(3.0, "tool0", (0.0, 0.0, 0.05)))
    for name in ("hostile.html", "hostile.md"):  # both pages of the one report
        write_report(made, str(folder / name), [str(urdf), str(trajectory)])
    return folder / "hostile.html", folder / "hostile.md"


@pytest.fixture(scope="session")
def browser(tmp_path_factory):  # type: ignore[no-untyped-def]
    """A headless Chromium for the whole session."""
    from browser import Browser, chromium

    chromium()
    started = Browser(tmp_path_factory.mktemp("chromium"))
    yield started
    started.close()
