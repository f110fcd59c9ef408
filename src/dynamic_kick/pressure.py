"""Centre of pressure from a foot's four strain gauges."""
import numpy as np

MIN_LOAD = 5.0  # N: below this the foot is taken as unloaded (the readings are noise)


def centre_of_pressure(forces, cleat_positions, min_load=MIN_LOAD):
    """(x, y) in the sole frame, clamped to the cleats' rectangle; None when the foot carries less than
    min_load newtons. forces and cleat_positions in FootPressure order (FL, FR, BL, BR)."""
    f = np.clip(np.asarray(forces, float), 0.0, None)
    total = f.sum()
    if total < min_load:
        return None
    pos = np.asarray(cleat_positions, float)
    cop = f @ pos / total
    lo, hi = pos.min(axis=0), pos.max(axis=0)
    return np.clip(cop, lo, hi)
