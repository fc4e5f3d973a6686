"""The one error type of the bag modules: a bag that cannot be read or written as asked."""
from __future__ import annotations


class BagError(ValueError):
    """A bag problem the user can act on; ``str(err)`` is a one-line explanation."""
