"""``paastar bench``'s machinery, apart from the command and the analysis of levels:

* :mod:`.harness` — the paper's experiment (plain A* and PAA* per ordered ledge pair, timed
  and traced separately), the precompute crossover and the all-pairs counts;
* :mod:`.render` — the results as Rich tables, JSON, CSV and a box-plot PNG.

The harness's names are importable from here too (``from paastar_cli.bench import PAPER_MAPS``).
"""

from __future__ import annotations

from .harness import *  # noqa: F403
from .harness import __all__ as __all__
