"""scara_sym.notebooks.setup: the notebooks' shared first line."""
from __future__ import annotations

import numpy as np
import pytest

from scara_sym.notebooks import NotebookError, setup


@pytest.fixture
def printoptions():
    saved = np.get_printoptions()
    yield
    np.set_printoptions(**saved)


def test_setup_sets_four_fixed_decimals_and_makes_a_fresh_folder(printoptions):
    assert setup() is None
    assert np.array2string(np.array([1.0, 2e-9])) == "[1.0000 0.0000]"
    a, b = setup("nb99"), setup("nb99")
    assert a != b and a.is_dir() and b.is_dir() and a.name.startswith("scara_sym_nb99_")
    (a / "figure.png").write_bytes(b"")


@pytest.mark.parametrize("name", ["", "../x", "a b", "x" * 41, 5])
def test_setup_refuses_a_name_that_is_no_short_word(name, printoptions):
    with pytest.raises(NotebookError, match="setup: name"):
        setup(name)
