"""The versions of the required packages, checked when ``colregs_gym`` is imported: a neighbour
package that pins an older gymnasium (d3rlpy pins 1.0.0) would otherwise break the import with an
``ImportError`` deep inside (``cannot import name 'AutoresetMode'``) that names neither the version
needed nor the fix. Importing this module runs the check. The floors are pyproject.toml's ``dependencies`` (a test keeps them equal)."""

from __future__ import annotations

import re

__all__ = ["REQUIRED", "check_versions"]

#: Each required package and its oldest supported version (pyproject.toml's ``dependencies``).
REQUIRED = {"numpy": "1.24", "gymnasium": "1.1"}


def _release(version: str) -> tuple[int, ...]:
    """The release numbers of a version string (``"1.0.0rc1"`` -> ``(1, 0, 0)``)."""
    m = re.match(r"\d+(?:\.\d+)*", version)
    return tuple(int(x) for x in m.group(0).split(".")) if m else ()


def check_versions(installed: dict[str, str] | None = None) -> None:
    """Raises an ``ImportError`` naming the package, the version found, the version needed and the
    fix when a required package is older than its floor. ``installed``: name -> version (default:
    the imported packages' ``__version__``)."""
    if installed is None:
        import gymnasium
        import numpy

        installed = {"numpy": numpy.__version__, "gymnasium": gymnasium.__version__}
    for name, floor in REQUIRED.items():
        have = installed.get(name)
        if have is not None and _release(have) < _release(floor):
            raise ImportError(
                f"colregs-gym needs {name} >= {floor}, but {name} {have} is installed (another package may pin "
                f"it, e.g. d3rlpy pins gymnasium 1.0.0). Fix: pip install '{name}>={floor}', or install "
                "colregs-gym in a virtual environment of its own (python -m venv)"
            )


check_versions()
