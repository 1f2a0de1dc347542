"""Ship the arm's model and the course inside the wheel.

``pip install .`` carries ``models/`` (the MJCF) as ``meiosis_lab/models`` and the course
(``notebooks/`` with ``notebooks/img``, and ``assignments/``) as ``meiosis_lab/course``, so
``meiosis-lab lab`` works from a plain pip install with no checkout.
"""

import pathlib
import shutil

from setuptools import setup
from setuptools.command.build_py import build_py

ROOT = pathlib.Path(__file__).parent
# source folder -> folder inside the package, and what is left out
SHIPPED = {
    "models": ("models", ("*.md",)),
    "notebooks": ("course/notebooks", (".ipynb_checkpoints", "__pycache__")),
    "assignments": ("course/assignments", (".ipynb_checkpoints", "__pycache__")),
}


class BuildWithData(build_py):
    def run(self):
        super().run()
        for source, (inside, ignore) in SHIPPED.items():
            target = pathlib.Path(self.build_lib) / "meiosis_lab" / inside
            shutil.copytree(ROOT / source, target, dirs_exist_ok=True, ignore=shutil.ignore_patterns(*ignore))


# JupyterLab and Jupyter server settings for every server in the environment (meiosis_lab/jupyter/README.md)
DATA_FILES = [
    ("share/jupyter/lab/settings", ["meiosis_lab/jupyter/overrides.json"]),
    ("etc/jupyter/jupyter_server_config.d", ["meiosis_lab/jupyter/meiosis_lab.json"]),
]

setup(cmdclass={"build_py": BuildWithData}, data_files=DATA_FILES)
