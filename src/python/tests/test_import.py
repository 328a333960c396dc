"""import bipedsim under an interpreter that cannot import NumPy: an ImportError that names the
interpreter and what to install (the module needs NumPy for every array it makes)."""
import os
import platform
import subprocess
import sys

import pytest

# NumPy hidden as if it were not installed: a finder ahead of the others that does not find it.
HIDE_NUMPY = """
import sys

class NoNumpy:
    def find_spec(self, name, path=None, target=None):
        if name == "numpy" or name.startswith("numpy."):
            raise ModuleNotFoundError("No module named 'numpy'", name="numpy")
        return None

sys.meta_path.insert(0, NoNumpy())
try:
    import bipedsim
except ImportError as e:
    print(e)
    sys.exit(0)
sys.exit("bipedsim imported without NumPy")
"""


def import_without_numpy(python):
    done = subprocess.run([python, "-c", HIDE_NUMPY], capture_output=True, text=True,
                          env=dict(os.environ), check=False)
    assert done.returncode == 0, done.stdout + done.stderr
    return done.stdout.strip()


def test_without_numpy_the_import_names_the_interpreter_and_what_to_install():
    message = import_without_numpy(sys.executable)
    assert message == (
        f"bipedsim needs NumPy, which {sys.executable} (Python {platform.python_version()}) "
        "cannot import (No module named 'numpy'): apt-get install python3-numpy "
        "(or pip install numpy)")


def test_another_interpreter_is_told_the_one_bipedsim_was_built_for(tmp_path):
    # The same Python under another name (as a virtualenv's python is): that name is the one
    # said, and the interpreter the module was built for is offered.
    other = tmp_path / "python3"
    os.symlink(sys.executable, other)
    message = import_without_numpy(str(other))
    assert message.startswith(f"bipedsim needs NumPy, which {other} (Python "), message
    assert "apt-get install python3-numpy (or pip install numpy)" in message
    assert message.endswith(f"; or use {sys.executable}, the Python bipedsim was built for"), message
