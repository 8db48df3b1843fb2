"""Where the repository and the two LIGGGHTS binaries are."""
import os
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
# our build (scripts/build.sh); SLAKING_LIGGGHTS overrides it
OUR_BINARY = Path(os.environ.get("SLAKING_LIGGGHTS", REPO / "build" / "liggghts"))
# Debian's stock LIGGGHTS 3.8.0, the baseline; STOCK_LIGGGHTS overrides it
STOCK_BINARY = Path(os.environ.get("STOCK_LIGGGHTS", "/usr/bin/liggghts"))
