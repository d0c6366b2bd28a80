#!/usr/bin/env python3
"""The paper's Figure 13 traced from Python, and the period of its oscillation fitted.

A wind of 1.2 along +x bends frond's default plant and is cut at 0.7 s (the window closing);
the stem restores toward its rest shape and then swings past it with shrinking peaks. This
script steps the plant with the frond module, reads the stem tip's x every step, fits a damped
oscillation to the swing and compares the fitted period with the model's law
(docs/motion-model.md, "Oscillation mode"): period = 2 pi * oscillationSpeed / sqrt(rigidity),
with frond's default oscillationSpeed 0.078 s and the stem's rigidity 0.85.

Run it with the module on the path (after cmake --install, PREFIX/lib/python3/dist-packages):
    PYTHONPATH=build/release/python python3 examples/python/figure13_period.py
It exits 1 if the fit and the law differ by more than 5%.
"""
import math
import sys

import numpy as np

import frond

CUT_AT = 0.7              # s
SECONDS_AFTER = 4.0       # s of swing traced after the cut
OSCILLATION_SPEED = 0.078  # s * sqrt(rigidity): frond's default motion.oscillation_speed
STEM_RIGIDITY = 0.85      # frond's default stem rigidity across the stem (motion.stem.rigidity.x)
CYCLES = 3                # frond's default motion.oscillation_cycles: the swing lasts 3 periods


def trace_cut():
    """Rows of frond's trace columns from the cut on, as a structured numpy array."""
    field = frond.Field(wind=(1.2, 0.0, 0.0))
    while field.time < CUT_AT - 1e-9:
        field.step()
    field.set_wind([0.0, 0.0, 0.0])
    rows = []
    for _ in range(int(round(SECONDS_AFTER / field.dt))):
        field.step()
        rows.append(field.sample(0))
    return np.array(rows)


def fit_period(t, x):
    """The period P of the model's swing, fitted to x(t) from the moment it passes rest (s = 0):
        x = A [(1 - s/T) sin(2 pi s/P) + (P / (2 pi T)) (1 - cos(2 pi s/P))],  T = CYCLES P,
    the closed form of the damped cosine the paper gives the angular velocity (docs/motion-model.md):
    linear least squares in A for each P on a fine grid, the P of least residual."""
    s = t - t[0]
    best = (math.inf, None)
    for period in np.arange(0.2, 1.2, 0.0005):
        total = CYCLES * period
        phase = 2 * np.pi * s / period
        swing = (1 - s / total) * np.sin(phase) + period / (2 * np.pi * total) * (1 - np.cos(phase))
        shape = np.where(s < total, swing, 0.0)
        amplitude = float(shape @ x) / float(shape @ shape)
        residual = float(np.sum((amplitude * shape - x) ** 2))
        if residual < best[0]:
            best = (residual, period)
    return best[1]


def main():
    rest_x = frond.Field(wind=(0.0, 0.0, 0.0)).sample(0)["stem_tip_x"]
    rows = trace_cut()
    x_all = rows["stem_tip_x"].astype(np.float64) - rest_x
    # The stem's swing begins where its tip first passes its rest position after the cut.
    passes = np.where(np.sign(x_all[1:]) != np.sign(x_all[:-1]))[0]
    start = int(passes[0]) + 1
    law = 2 * math.pi * OSCILLATION_SPEED / math.sqrt(STEM_RIGIDITY)
    window = slice(start, start + int(round(CYCLES * law / (rows["t"][1] - rows["t"][0]))))
    t, x = rows["t"][window], x_all[window]
    period = fit_period(t, x.astype(np.float64))
    print(f"frond {frond.__version__}: Figure 13, wind 1.2 along +x cut at {CUT_AT} s")
    print(f"the stem tip passes rest at t = {t[0]:.3f} s and swings up to {1000 * np.abs(x).max():.1f} mm past it")
    print(f"fitted period {period:.4f} s; the law 2 pi 0.078 / sqrt(0.85) = {law:.4f} s "
          f"({100 * (period / law - 1):+.1f}%)")
    return 0 if abs(period / law - 1) <= 0.05 else 1


if __name__ == "__main__":
    sys.exit(main())
