"""Dynamic Movement Primitives (learn/dmp): see help(ltldmp.dmp.Dmp)."""

from ._ltldmp.dmp import Dmp

__all__ = ["Dmp"]
