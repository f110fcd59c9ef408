"""Centre of pressure from a foot's four strain gauges."""
import numpy as np

MIN_LOAD = 5.0  # N: below this the foot is taken as unloaded (the readings are noise)


def centre_of_pressure(forces, cleat_positions, min_load=MIN_LOAD):
    """(x, y) in the sole frame, clamped to the cleats' rectangle; None when the foot carries less than
    min_load newtons. forces and cleat_positions in FootPressure order (FL, FR, BL, BR)."""
    # plain Python: four numbers, where numpy's per-call overhead would cost more than the sums
    f = [max(float(v), 0.0) for v in forces]
    total = sum(f)
    if total < min_load:
        return None
    xs = [c[0] for c in cleat_positions]
    ys = [c[1] for c in cleat_positions]
    x = sum(fi * xi for fi, xi in zip(f, xs)) / total
    y = sum(fi * yi for fi, yi in zip(f, ys)) / total
    return np.array([min(max(x, min(xs)), max(xs)), min(max(y, min(ys)), max(ys))])
