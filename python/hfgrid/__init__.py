"""hfgrid: harmonic-function path planning on grids (Connolly & Grupen 1993) and its emulated
analog chip. The names come from the extension hfgrid._hfgrid; docs/python.md describes them."""

from hfgrid._hfgrid import *  # noqa: F401,F403
from hfgrid._hfgrid import __version__  # noqa: F401
