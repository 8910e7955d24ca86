"""Contact between a clamp pad and the part.

- :mod:`twin.contact.models`: the contact models of the optimizer (Section 2.1): frictionless,
  point and soft contact, their wrench bases and description matrices. Every name is re-exported
  here, so ``from twin.contact import cone_margin`` keeps working.
- :mod:`twin.contact.felt`: the felt's law, pressure against compression (Winkler layer).
- :mod:`twin.contact.patch`: the felt patch of a pad pressed on the part's cylinder: its shape,
  pressure, centre of pressure, torsional friction and the soft-finger length e.
"""

from . import models
from .models import (
    CONTACT_MODELS,
    ContactModel,
    cone_margin,
    cone_use,
    contact_model,
    description_matrices,
    wrench_basis,
)

__all__ = [
    "CONTACT_MODELS",
    "ContactModel",
    "cone_margin",
    "cone_use",
    "contact_model",
    "description_matrices",
    "wrench_basis",
]


def __getattr__(name: str):
    """Any other name of the models (the module was twin/contact.py): one added there later is
    importable from twin.contact too."""
    try:
        return getattr(models, name)
    except AttributeError:
        raise AttributeError(f"module 'twin.contact' has no attribute {name!r}") from None
