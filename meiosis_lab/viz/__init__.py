"""The arm in 3-D: the meshcat ``Viewer``, the ``teach`` pendant and its ``Waypoints``.

meshcat and ipywidgets are imported here only (``pip install 'meiosis-lab[viz]'``).
"""

from .server import MeshcatServer
from .teach import Teach, teach
from .viewer import Viewer
from .waypoints import Waypoints

__all__ = ["MeshcatServer", "Teach", "Viewer", "Waypoints", "teach"]
