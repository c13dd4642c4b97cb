#!/usr/bin/env python3
"""Generates hairpin.csv, a planned route that doubles back around a hazard, and
hairpin-aslaid.csv, the as-laid route the hairpin scenario's true cable follows.

Run from the repository root: `pip install geographiclib==2.1 && python3 examples/routes/hairpin.py`.

Off Plymouth: 300 m east (course 090), then 180 degrees of turn to starboard over 300 m of
route (six alter courses of 30 degrees joined by five 60 m legs, courses 120 to 240) round a
wreck that lies inside the bend, then 300 m back west (course 270), 224 m south of the
approach. Each leg is a geodesic from GeographicLib; the RPL gives positions in degrees and
decimal minutes. The as-laid route moves each alter-course point by up to 6 m (in decimal
degrees, to 1 mm): the cable was laid a little wide of the bend and drifted north on the way
back.
"""

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import routekit  # noqa: E402

START = (50.0 + 19.0 / 60.0, -(4.0 + 12.0 / 60.0))
LEGS = [(90.0, 300.0)] + [(course, 60.0) for course in (120.0, 150.0, 180.0, 210.0, 240.0)] \
    + [(270.0, 300.0)]
# (north, east) metres per point: start, six alter courses, end.
ASLAID = [(3.0, 0.0), (2.0, 3.0), (0.0, 5.0), (-3.0, 5.0), (-5.0, 2.0), (-5.0, -1.0),
          (-3.0, -3.0), (2.0, -2.0)]

planned = routekit.walk(START, LEGS)
aslaid = [routekit.moved(p, dn, de) for p, (dn, de) in zip(planned, ASLAID)]
source = "examples/routes/hairpin.py"
(HERE / "hairpin.csv").write_text(routekit.rpl_rows(planned, source))
(HERE / "hairpin-aslaid.csv").write_text(routekit.rpl_rows(aslaid, source, decimal=True))
