"""How the robot YAML maker rounds a value (num) and spells it in YAML (text)."""


def num(x, digits=4):
    """x rounded to digits (no -0.0); anything not a number as it is."""
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        return x
    v = round(float(x), digits)
    return 0.0 if v == 0 else v


def text(v):
    """v as a YAML value: true/false, [a, b], a float's repr, "" for the empty string."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(text(x) for x in v) + "]"
    if isinstance(v, float):
        return repr(v)
    if v == "":
        return '""'
    return str(v)
