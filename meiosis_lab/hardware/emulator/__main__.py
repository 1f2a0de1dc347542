"""``python -m meiosis_lab.hardware.emulator``: serve the emulated bus (see ``pty_server``)."""

import sys

from .pty_server import main

sys.exit(main())
