# bench:terrain's hmm column: pydelatin (Python bindings of Michael Fogleman's hmm, a C++ greedy
# insertion TIN) on the heights bench/terrain.mjs wrote: `python3 bench/hmm.py FILE WIDTH HEIGHT
# MAX_ERROR [MAX_POINTS]` reads WIDTH x HEIGHT little-endian doubles (row-major) and prints one JSON
# line {"ms": build time, "points": vertices}. Only the build is timed (not Python's start-up or
# the read). Needs `pip install pydelatin`.
import json
import sys
import time

import numpy as np
from pydelatin import Delatin

path, width, height, max_error = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4])
max_points = int(sys.argv[5]) if len(sys.argv) > 5 else None
arr = np.fromfile(path, dtype="<f8").reshape(height, width)
t0 = time.perf_counter()
tin = Delatin(arr, height=height, width=width, max_error=max_error, max_points=max_points)
ms = (time.perf_counter() - t0) * 1000
print(json.dumps({"ms": ms, "points": int(len(tin.vertices))}))
