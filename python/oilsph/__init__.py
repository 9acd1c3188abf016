"""oilsph from Python: two-phase SPH for oil in water.

    import oilsph
    case = oilsph.Case.load("cases/dam_break_2d.toml")
    case.set("time.end", 0.2)
    print(case.check()["particles"])
    sim = oilsph.Simulation(case, out="out/py_dam_break", overwrite=True)
    sim.run(until=0.1, progress=True)
    x = sim.particles.position        # (n, 2) numpy view, no copy
    d = sim.diagnostics               # pandas DataFrame if pandas is installed, else dict

Runs write the same folder as ``oilsph run`` (snapshots, diagnostics.csv, checkpoint,
run.json). Studies: :mod:`oilsph.study` (local or on a Ray cluster). Validations:
``oilsph.validations()`` lists them, ``oilsph.validate(name, out=None, dx=None,
quick=False)`` runs one as ``oilsph validate`` does and returns its ``metrics.json`` as a
dict (``pass``, ``metrics``, ``drift``, ``report``...).
"""

from ._oilsph import (  # noqa: F401
    Case,
    CaseError,
    OilsphError,
    Particles,
    StudyError,
    UnstableError,
    __version__,
    validate,
    validations,
)
from . import _oilsph

__all__ = [
    "Case",
    "CaseError",
    "OilsphError",
    "Particles",
    "Simulation",
    "StudyError",
    "UnstableError",
    "study",
    "validate",
    "validations",
    "__version__",
]


def _frame(table):
    """A dict of column arrays as a pandas DataFrame when pandas is installed."""
    try:
        import pandas
    except ImportError:
        return table
    return pandas.DataFrame(table)


class Simulation(_oilsph.Simulation):
    """A simulation of a case with its output folder, as ``oilsph run`` writes it.

    ``Simulation(case, out=None, resume=False, overwrite=False, threads=None,
    checkpoint_every=None)``; ``out`` defaults to ``out/<case name>``. ``step()`` takes one
    time step, ``run(until=None, progress=False)`` runs to ``until`` (default: the end
    time) with the GIL released; Ctrl-C raises ``KeyboardInterrupt`` after a checkpoint.
    Use it as a context manager, or call ``close()``, to leave a resumable folder.
    """

    @property
    def diagnostics(self):
        """``diagnostics.csv`` so far: a DataFrame (pandas) or a dict of numpy arrays."""
        return _frame(self.diagnostics_table())

    @property
    def monitors(self):
        """``monitors.csv`` so far: a DataFrame (pandas) or a dict of numpy arrays."""
        return _frame(self.monitors_table())

    @property
    def gauges(self):
        """``gauges.csv`` so far: a DataFrame (pandas) or a dict of numpy arrays."""
        return _frame(self.gauges_table())


from . import study  # noqa: E402,F401
