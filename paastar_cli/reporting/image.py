"""Pictures of levels, routes and checks: the old single module, kept as a re-export.

The code now lives in :mod:`.canvas` (the level, marks, the legend strip, atomic PNG
writing), :mod:`.route_picture` (``paastar path --image``) and :mod:`.check_picture`
(``paastar check --image``). Every name that was importable here still is.
"""

from __future__ import annotations

from .canvas import *  # noqa: F403
from .canvas import __all__ as _canvas_all
from .check_picture import *  # noqa: F403
from .check_picture import __all__ as _check_all
from .route_picture import *  # noqa: F403
from .route_picture import __all__ as _route_all

__all__ = [*_canvas_all, *_route_all, *_check_all]
