"""``nearfar bench SPEC``: render scenes with sweeps of integrator settings, measure time and
error against a reference, and write ``results.json`` and ``report.html``.

The spec format, the reference cache, the reference-noise estimate and what results.json holds
are documented in docs/bench.md. The package, one step per module:

    spec           reading and checking a spec (JSON with comments, or TOML)
    scenes         loading a spec's scene (resolution override) and its camera
    references     reference images, their cache, the estimate of their own noise
    renders        one render through the compiled module
    denoise        OIDN on a render with its albedo and normal AOVs (the `path+oidn` competitor)
    gather_references  a cache's own error: against a many-ray gather from its GI solution
    records        where a cache method put its records, as a mask for the report
    runs           running a spec: ``run_bench``
    analysis       equal error, equal time, the reference's share of every relMSE
    formatting     the printed tables
    report_scenes  results as report pages: ``report_from_results``

The command line is nearfar.cli.bench (``python -m nearfar bench``).
"""

from .analysis import (default_targets, error_at_time, reference_noise_check, reference_relmse, summarize,
                       sweep_points, time_to_error)
from .denoise import OIDN_OPTIONS, load_pyoidn, oidn_denoise
from .errors import BenchError, MissingDependency
from .formatting import format_results
from .gather_references import CACHE_INTEGRATORS, gather_params
from .records import record_positions, records_aov, records_of_render, visible_records_mask
from .references import describe_reference, get_reference, reference_key
from .report_scenes import report_from_results
from .results_files import RESULTS_FORMAT
from .runs import run_bench
from .scenes import PinholeCamera, load_scene
from .spec import DEFAULT_REFERENCE, default_cache_dir, load_spec, normalize_spec

__all__ = [
    "BenchError", "CACHE_INTEGRATORS", "DEFAULT_REFERENCE", "MissingDependency", "OIDN_OPTIONS", "gather_params",
    "load_pyoidn", "oidn_denoise", "PinholeCamera", "RESULTS_FORMAT", "default_cache_dir", "default_targets",
    "describe_reference", "error_at_time", "format_results", "get_reference", "load_scene", "load_spec",
    "normalize_spec", "record_positions", "records_aov", "records_of_render", "reference_key", "reference_noise_check",
    "reference_relmse", "report_from_results", "run_bench", "summarize", "sweep_points", "time_to_error",
    "visible_records_mask",
]
