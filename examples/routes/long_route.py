#!/usr/bin/env python3
"""Generates route-100km.geojson, a planned 100 km route with twelve alter-course points, and
route-100km-aslaid.csv, the as-laid route the 100 km scenario's true cable follows.

Run from the repository root: `pip install geographiclib==2.1 && python3 examples/routes/long_route.py`.

From a landing near Lizard Point south-west across the western Channel approaches: 13 legs
of 5 to 11 km (100.0 km in all), alter courses of 8 to 40 degrees to either side. Each leg is
a geodesic from GeographicLib; the GeoJSON gives decimal degrees to 1e-9.

The as-laid route moves each alter-course point square to the route by an amount that grows
along it, from 2 m at the landing (where the lay was watched closely) to 11 m at the far
end, alternating sides: the prior's error varies along the route. Decimal degrees to 1e-8.
"""

import math
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import routekit  # noqa: E402

START = (49.95, -5.20)
LEGS = [(200.0, 6000.0), (215.0, 8000.0), (240.0, 9000.0), (232.0, 7000.0), (250.0, 10000.0),
        (262.0, 8000.0), (245.0, 6000.0), (228.0, 9000.0), (236.0, 7000.0), (256.0, 8000.0),
        (270.0, 5000.0), (258.0, 6000.0), (246.0, 11000.0)]
assert abs(sum(length for _, length in LEGS) - 100000.0) < 1e-6

planned = routekit.walk(START, LEGS)
aslaid = []
for i, point in enumerate(planned):
    # Square to the mean of the courses either side, to starboard on even points.
    before = LEGS[max(i - 1, 0)][0]
    after = LEGS[min(i, len(LEGS) - 1)][0]
    normal = math.radians(0.5 * (before + after) + 90.0)
    offset = (2.0 + 9.0 * i / (len(planned) - 1)) * (1.0 if i % 2 == 0 else -1.0)
    aslaid.append(routekit.moved(point, offset * math.cos(normal), offset * math.sin(normal)))
source = "examples/routes/long_route.py"
(HERE / "route-100km.geojson").write_text(
    routekit.geojson_text(planned, "100 km planned route", source))
(HERE / "route-100km-aslaid.csv").write_text(routekit.rpl_rows(aslaid, source, decimal=True))
