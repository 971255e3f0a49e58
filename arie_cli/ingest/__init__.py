"""Ingest: STL/STEP files -> closed bodies in millimetres (see :mod:`.readers`)."""

from arie_cli.ingest.readers import (Body, BrepCylinder, check_plausible_size, largest_extent_mm,
                                     read_meshes)

__all__ = ["Body", "BrepCylinder", "read_meshes", "check_plausible_size", "largest_extent_mm"]
