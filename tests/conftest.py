"""Shared fixtures.  Tests mirror the package layout (test_params, test_physics, ...)."""

import pytest

from dustmap.model.params import load_params


@pytest.fixture(scope="session")
def params():
    """The default parameter set (Güttler et al. 2010, Table 2)."""
    return load_params()


#: Experiments of Table 1 per panel, as the Sect. 4 panel paragraphs name them
#: (configs/experiments.yaml quotes the sentences).
PANEL_EXPERIMENTS = {
    "pp": [1, 2, 3, 5, 9, 11],
    "pP": [4, 6, 12, 13, 14],
    "cc": [],
    "cC": [12],
    "cp": [19],
    "pc": [19],
    "cP": [7, 8, 12, 13, 14],
    "pC": [4, 9, 10, 15, 16, 17, 18],
}
