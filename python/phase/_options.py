"""Method names and method settings, checked before anything runs."""
from . import _phase


def method_options(method, options):
    """The method's own settings as text for makeStepper; ValueError for an unknown one."""
    known = _phase.method_info(method)["options"]
    out = {}
    for name, value in options.items():
        if name not in known:
            valid = ", ".join(sorted(known)) or "none"
            raise ValueError(f"unknown option '{name}' for method '{method}'; its options are: "
                             f"{valid}")
        out[name] = str(value).lower() if isinstance(value, bool) else str(value)
    return out
