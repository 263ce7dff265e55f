import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))


@pytest.fixture(autouse=True)
def _own_current_folder(tmp_path_factory, monkeypatch):
    """Every test runs in a fresh empty current folder, so that none reads or writes the
    folder pytest was started from (its runs/, configs/, ...) or depends on what a user
    left there (issue 9). Tests that need a file of the repository name it by path
    (helpers.ROOT)."""
    monkeypatch.chdir(tmp_path_factory.mktemp("cwd"))


@pytest.fixture(scope="session", autouse=True)
def _compiled_core():
    """Compile the simulation core first, once (numba caches it beside the sources), so
    that no test's output depends on whether an earlier test happened to compile it: a
    command run on a cold cache says so on stderr (auvpf.cli.compile_notice), which tests
    of exact stderr would otherwise see in a fresh clone only. Tests of the notice use
    their own cache (NUMBA_CACHE_DIR) or replace auvpf.simulate.compiled."""
    from auvpf import simulate
    from helpers import helix_mission

    for method, mission in (("bs3", lambda: helix_mission(duration=0.2)),
                            ("rk4", lambda: helix_mission(step=0.01, duration=0.2))):  # fmt: skip
        if not simulate.compiled(method):
            simulate.run(mission())
