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
