"""Parameter studies (``rotordtf sweep``): many models from one, locally or on a Dask cluster.

    from rotordtf.sweep import prepare, run
    study = prepare(model, ["bearings.B1.kxx,bearings.B1.kyy=1e7:5e7:21"], ["critical"])
    result = run(study, "reports/study", jobs=2)      # sweep.csv, sweep.json, sweep.png

See :mod:`rotordtf.sweep.params` (paths, ranges, distributions, designs),
:mod:`rotordtf.sweep.collect` (what is gathered) and
:mod:`rotordtf.sweep.study` (evaluation, executors, incremental CSV, resume).
"""

from .params import SweepError
from .study import RunResult, Study, connect, evaluate, prepare, run

__all__ = ["SweepError", "Study", "RunResult", "prepare", "run", "evaluate", "connect"]
