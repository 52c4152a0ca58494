"""The paper's reference values (Tables 4-5) and the levels of its experiment, for every table and figure here."""

from __future__ import annotations

LEVELS = {3400.0: "Congested", 2400.0: "Moderate", 1400.0: "Light"}
PENETRATIONS = (0.0, 0.3, 0.7, 1.0)
# the paper's Tables 4 and 5: (demand, class) -> values at 0, 30, 70, 100 % CAVs
PAPER_SPEED = {
    (3400.0, "ramp"): (9.07, 13.61, 17.47, 19.01), (2400.0, "ramp"): (14.88, 16.55, 18.15, 19.07),
    (1400.0, "ramp"): (17.84, 18.52, 19.07, 19.11), (3400.0, "mainline"): (14.32, 17.28, 18.65, 18.90),
    (2400.0, "mainline"): (18.26, 18.48, 18.94, 19.14), (1400.0, "mainline"): (18.94, 18.98, 19.07, 19.24),
}
PAPER_FUEL = {
    (3400.0, "ramp"): (167.5, 122.88, 91.13, 77.24), (2400.0, "ramp"): (119.71, 105.12, 86.67, 75.38),
    (1400.0, "ramp"): (93.59, 86.89, 77.97, 75.14), (3400.0, "mainline"): (121.64, 95.83, 81.29, 76.70),
    (2400.0, "mainline"): (85.22, 82.20, 76.65, 73.12), (1400.0, "mainline"): (74.89, 74.43, 74.52, 72.9),
}
