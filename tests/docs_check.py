"""Shared check of the tests that require numpydoc documentation of every public argument."""

import inspect
import re


def public_callables(modules, *, methods=False):
    """(qualified name, function) for the public functions (and, optionally, methods) of modules."""
    for module in modules:
        for name, obj in vars(module).items():
            if name.startswith("_") or getattr(obj, "__module__", None) != module.__name__:
                continue
            if inspect.isfunction(obj):
                yield f"{module.__name__}.{name}", obj
            elif methods and inspect.isclass(obj):
                for mname, meth in vars(obj).items():
                    if not mname.startswith("_") and inspect.isfunction(meth) and mname != "to_dict":
                        yield f"{module.__name__}.{name}.{mname}", meth


def undocumented_arguments(func):
    """Arguments of ``func`` without a numpydoc line ``name : type`` (or ``a, name : type``; ``*args``)."""
    doc = inspect.getdoc(func) or ""
    if not doc:
        return ["(no docstring)"]
    missing = []
    for pname in inspect.signature(func).parameters:
        if pname in ("self", "cls"):
            continue
        # "name : type", "a, name : type", or "*args : type" / "**kw : type" as numpydoc writes them
        if not re.search(rf"(^|\n)\s*(\w+,\s*)*\**{pname}(\s*,[\w\s,]*)?\s*:", doc):
            missing.append(pname)
    return missing
