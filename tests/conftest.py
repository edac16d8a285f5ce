"""Test-suite configuration.

* Third-party plugins installed in the environment are never loaded by the tests.
* Strip tables are cached in ``$TMPDIR/railvib-test-cache`` unless ``RAILVIB_CACHE_DIR`` is set.
* Hypothesis profiles (choose with ``HYPOTHESIS_PROFILE`` or ``--hypothesis-profile``):

  - ``ci`` (the default under ``CI=true``): 30 random examples per property, new ones every
    run (not derandomised: each CI run explores other cases), no example database (CI
    machines do not keep it), no deadline; a failure prints the ``@reproduce_failure`` blob
    that replays it anywhere.
  - ``dev`` (the default otherwise): 100 random examples, the local database in
    ``.hypothesis/`` replays earlier failures first.
  - ``thorough``: 1000 random examples, no database; the slow suite runs every property with
    it (``tests/properties/test_thorough_profile.py``).
"""

import os

os.environ["RAILVIB_LOAD_ENTRYPOINTS"] = "0"
# Under pytest-xdist (the README's `-n 2`) the test processes already use both cores: the
# library's own worker pools would only oversubscribe them.
if os.environ.get("PYTEST_XDIST_WORKER"):
    os.environ.setdefault("RAILVIB_WORKERS", "1")
# Strip tables built by the tests are cached outside the user's home (reused across runs).
os.environ.setdefault("RAILVIB_CACHE_DIR",
                      os.path.join(__import__("tempfile").gettempdir(), "railvib-test-cache"))

import pytest  # noqa: E402
from hypothesis import HealthCheck, settings  # noqa: E402

settings.register_profile("ci", max_examples=30, deadline=None, derandomize=False,
                          database=None, print_blob=True,
                          suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("dev", max_examples=100, deadline=None, print_blob=True)
settings.register_profile("thorough", max_examples=1000, deadline=None, database=None,
                          print_blob=True, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci" if os.environ.get("CI") else "dev"))


# -- pytest-xdist: which tests share a process --------------------------------------------------
# With ``--dist loadgroup`` every test file is one group (its module fixtures are computed once),
# except that a figure's regression file and its statement tests form one group: they compute
# the same figure data, and in two processes one of them would only wait for the other's cache
# entry while a core idles (likewise two fault files that share a package fixture).
_FIGURE_GROUPS = {
    "tests/regression/test_figure_07.py": "figure-07",
    "tests/paper/test_figure_07_statements.py": "figure-07",
    "tests/regression/test_figure_09.py": "figure-09",
    "tests/paper/test_figure_09_statements.py": "figure-09",
    "tests/regression/test_figure_10.py": "figures-10-11",
    "tests/regression/test_figure_11.py": "figures-10-11",
    "tests/paper/test_figure_10_11_statements.py": "figures-10-11",
    "tests/regression/test_figure_12.py": "figure-12",
    "tests/paper/test_figure_12_statements.py": "figure-12",
    "tests/regression/test_figure_13.py": "figures-13-15",
    "tests/regression/test_figure_14.py": "figures-13-15",
    "tests/regression/test_figure_15.py": "figures-13-15",
    "tests/paper/test_figure_13_15_statements.py": "figures-13-15",
    "tests/regression/test_figure_16.py": "figure-16",
    "tests/paper/test_figure_16_statements.py": "figure-16",
    "tests/regression/test_figure_17.py": "figure-17",
    "tests/paper/test_figure_17_statements.py": "figure-17",
}

#: Every xdist group of more than one file: the figures', and the two fault files that start
#: from the package's cold ``railvib run`` (``cli_reference``, a child process) compute it once.
_GROUPS = {**_FIGURE_GROUPS,
           "tests/faults/test_damage.py": "faults-command-line",
           "tests/faults/test_interrupts.py": "faults-command-line"}


#: Test files whose computations run on the strip tables of the Table 2 grounds on the nominal
#: interface (Ns = 8) in the test cache: they get :func:`full_range_tables` first.
_ON_THE_NOMINAL_TABLES = set(_FIGURE_GROUPS) | {"tests/paper/test_figure_07_statements.py",
                                                "tests/unit/test_user_guide_examples.py"}


@pytest.fixture(scope="session")
def full_range_tables():
    """The strip tables of the soft and stiff ground on the nominal interface for the default
    scenario's bands (1-250 Hz at 250 km/h), in the test cache.

    A cached table serves every smaller box of its ground and interface, so that with these in
    place every figure, statement and guide example on those grounds reads one table each:
    without them a test that runs first builds a table for its own smaller box, and the next
    one with a larger box another (in a single process the order of the files gave this by
    chance, under pytest-xdist it did not: four more tables, ~20 s CPU). Two xdist workers
    start with different grounds, so that they build one each at the same time.
    """
    import railvib

    names = ["nominal-soft", "nominal-stiff"]
    worker = os.environ.get("PYTEST_XDIST_WORKER", "gw0")
    if int("0" + "".join(filter(str.isdigit, worker))) % 2:
        names.reverse()
    for name in names:
        railvib.build(name).ground          # builds the table, or reads it from the cache


def pytest_collection_modifyitems(config, items):
    for item in items:
        path = item.nodeid.split("::", 1)[0]
        if path in _ON_THE_NOMINAL_TABLES:
            getattr(item, "fixturenames", []).insert(0, "full_range_tables")
    if not config.pluginmanager.hasplugin("xdist"):
        return
    for item in items:
        path = item.nodeid.split("::", 1)[0]
        item.add_marker(pytest.mark.xdist_group(_GROUPS.get(path, path)))
