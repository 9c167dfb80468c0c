"""Shared fixtures. GL tests use the ``gl`` fixture: without a context they skip locally and
FAIL when ``GLFX_REQUIRE_GL=1`` (as in CI), so a missing driver can never pass silently."""
import os
import warnings
from pathlib import Path

import numpy as np
import pytest

os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
# The tests run from a checkout, whose hidden grading tests live outside the package (so an
# installed glfx never has them): point the grader at them even when glfx is installed from a wheel.
os.environ.setdefault("GLFX_HIDDEN_TESTS", str(Path(__file__).resolve().parent.parent / "grading" / "hidden"))


@pytest.fixture(scope="session")
def gl():
    from glfx import context
    try:
        return context.default()
    except Exception as e:  # noqa: BLE001
        if context.require_gl():
            pytest.fail(f"GLFX_REQUIRE_GL is set but no OpenGL context could be created: {e}")
        pytest.skip(f"no OpenGL context: {e}")


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


@pytest.fixture(scope="session")
def artifacts(tmp_path_factory):
    """Folder for images written by failing image assertions."""
    d = os.environ.get("GLFX_TEST_ARTIFACTS")
    if d:
        os.makedirs(d, exist_ok=True)
        from pathlib import Path
        return Path(d)
    return tmp_path_factory.mktemp("artifacts")


def pytest_configure(config):
    warnings.filterwarnings("ignore", category=DeprecationWarning, module="pyrender")
