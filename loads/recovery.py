"""Kept for scripts written before the reorganization of loads/: the same names from
:mod:`loads.response.recovery`."""

from loads.response.recovery import (
    LoadCase,
    ModalSystem,
    TransientLoads,
    direct,
    integrate,
    load_case,
    modal_system,
    recover,
)

__all__ = ["LoadCase", "ModalSystem", "TransientLoads", "direct", "integrate", "load_case",
           "modal_system", "recover"]
