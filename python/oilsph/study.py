"""Studies from Python: ``plan``, ``run`` (here, or on a Ray cluster) and ``report``.

The study folder, the variants' folders, ``summary.csv`` and the report are the same
whichever executor runs the variants, and the same as ``oilsph study`` writes:

    import oilsph.study
    plan = oilsph.study.plan("studies/table1.toml")
    states = oilsph.study.run("studies/table1.toml", executor="ray")
    print(oilsph.study.report("studies/table1.toml"))

With ``executor="ray"`` each variant is one Ray task with ``num_cpus`` equal to its
threads; a task that fails is retried once, then the variant is marked failed (its
``error.txt`` says why, and each failed attempt is a line of ``failures.log`` in the study
folder). Variants that have completed are skipped, interrupted ones
resume from their checkpoints. On a cluster the study folder must be on a file system
that every node sees at the same path, and every node needs ``oilsph`` installed.

From the shell: ``python -m oilsph.study run STUDY --executor ray [--address ADDR]``
(``oilsph study run STUDY --executor ray`` calls this).
"""

import argparse
import json
import os
import sys

from . import _oilsph
from ._oilsph import OilsphError

__all__ = ["plan", "folder", "run", "report", "states", "ExecutorError"]

EXECUTORS = ("local", "ray")


class ExecutorError(OilsphError):
    """An executor that cannot be used (unknown, or Ray not installed)."""


def plan(path, out=None, overrides=None):
    """Plans the study file ``path`` into ``out`` (default ``out/studies/<name>``) and
    returns the plan as a dict (``name``, ``dir``, ``overrides``, ``variants`` with their
    ``name``, ``case_file``, ``out``, ``command``, ``particles``, ...). ``overrides`` is a
    list of ``"KEY=VALUE"`` applied to every variant after the study's own (as
    ``oilsph study plan --set``), e.g. ``["resolution.dx=0.02"]`` for a coarse survey.
    ``None`` (the default) takes those the folder was planned with, so that ``run``,
    ``report`` and ``states`` of a coarse survey's folder stay coarse; ``[]`` plans the
    study as written."""
    given = None if overrides is None else list(overrides)
    return json.loads(_oilsph.study_plan(os.fspath(path), _fs(out), given))


def folder(path, out=None):
    """The study folder: ``out``, else the default of the study file (``out/studies/<name>``)."""
    return os.fspath(out) if out is not None else str(_oilsph.study_folder(os.fspath(path)))


def states(path, out=None, overrides=None):
    """The state of each variant (``completed``, ``not run``, ``interrupted``,
    ``unstable``, ``failed``, ``run of another case``) as a dict by name, from the study
    folder."""
    p = plan(path, out, overrides)
    return {name: state for name, state, _ in _oilsph.study_states(p["dir"])}


def report(path, out=None, pictures=True, overrides=None):
    """Writes the study's report (``report.md``, ``summary.csv``, plots and, unless
    ``pictures`` is False, pictures) and returns its path."""
    p = plan(path, out, overrides)
    return str(_oilsph.study_report(p["dir"], pictures))


def run(path, executor="local", address=None, out=None, jobs=1, threads=None, only=None,
        pictures=True, write_report=True, overrides=None):
    """Runs the variants of the study ``path`` that have not completed and returns
    ``{name: state}``.

    ``executor="local"`` runs ``jobs`` variants at a time on this machine sharing
    ``threads`` (default: all cores), as ``oilsph study run --jobs``. ``executor="ray"``
    runs each variant as a Ray task with ``threads`` threads (default 1) and
    ``num_cpus=threads``, on the cluster at ``address`` (default: the one Ray finds, or a
    local instance). ``only`` is a list of name patterns (``*`` for any characters);
    ``overrides`` as in ``plan``. The report is written at the end unless ``write_report``
    is False.
    """
    if executor not in EXECUTORS:
        raise ExecutorError(
            f"executor {executor!r} is not known\n  fix: give one of {', '.join(EXECUTORS)}")
    where = folder(path, out)
    if executor == "ray":
        # Ray's workers need not share this process's working directory: the plan's paths
        # are made absolute.
        where = os.path.abspath(where)
    p = plan(path, where, overrides)
    only = list(only or [])
    if executor == "local":
        rows = _oilsph.study_run(p["dir"], jobs, threads, only)
        result = {name: state for name, state, _ in rows}
    else:
        result = _run_ray(p, address, threads or 1, _oilsph.study_select(p["dir"], only))
    if write_report:
        _oilsph.study_report(p["dir"], pictures)
    return result


def _fs(p):
    return None if p is None else os.fspath(p)


class VariantFailed(Exception):
    """Raised inside a Ray task when its variant could not run, so that Ray retries it."""


FAILURES_FILE = "failures.log"


def _run_variant_task(plan_dir, name, threads):
    """One Ray task: runs one variant into the study folder (see ``study_run_variant``).
    A failed attempt is appended to ``failures.log`` in the study folder and raised, so
    that Ray retries it."""
    state, message = _oilsph.study_run_variant(plan_dir, name, threads)
    if state == "failed":
        import socket
        with open(os.path.join(plan_dir, FAILURES_FILE), "a") as f:
            f.write(f"{name} on {socket.gethostname()}: {message}\n")
        raise VariantFailed(f"{name}: {message}")
    return state


def _run_ray(p, address, threads, names):
    try:
        import ray
    except ImportError:
        raise ExecutorError(
            "the Ray executor needs Ray, which is not installed\n"
            "  fix: pip install 'ray[default]' (or pip install '.[ray]' from the oilsph "
            "repository), or use executor='local'") from None
    started_here = False
    if not ray.is_initialized():
        kwargs = {"address": address} if address else {}
        ray.init(log_to_driver=False, **kwargs)
        started_here = True
    try:
        task = ray.remote(num_cpus=threads, max_retries=1, retry_exceptions=True)(
            _run_variant_task)
        refs = {name: task.remote(p["dir"], name, threads) for name in names}
        result = {}
        try:
            for name, ref in refs.items():
                try:
                    result[name] = ray.get(ref)
                except ray.exceptions.RayError:
                    # Failed twice (or the worker died twice): the variant's error.txt has
                    # the reason; a worker that died may have left none.
                    result[name] = "failed"
                    err = os.path.join(_variant_out(p, name), "error.txt")
                    try:
                        if not os.path.exists(err):
                            os.makedirs(os.path.dirname(err), exist_ok=True)
                            with open(err, "w") as f:
                                f.write("the Ray task failed twice (its worker died)\n")
                    except OSError:
                        pass  # the variant's folder itself is what failed
        except KeyboardInterrupt:
            for ref in refs.values():
                ray.cancel(ref)
            raise
        return result
    finally:
        if started_here:
            ray.shutdown()


def _variant_out(p, name):
    for v in p["variants"]:
        if v["name"] == name:
            return v["out"]
    raise KeyError(name)


def main(argv=None):
    """``python -m oilsph.study plan|run|report STUDY [options]``."""
    ap = argparse.ArgumentParser(prog="python -m oilsph.study", description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="command", required=True)
    for name in ("plan", "run", "report"):
        s = sub.add_parser(name)
        s.add_argument("study")
        s.add_argument("--out")
        s.add_argument("--no-pictures", action="store_true")
        s.add_argument("--dx", type=float)
        s.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
        s.add_argument("--no-overrides", action="store_true",
                       help="plan the study as written, without the folder's overrides")
        if name == "run":
            s.add_argument("--executor", choices=EXECUTORS, default="local")
            s.add_argument("--address")
            s.add_argument("--jobs", type=int, default=1)
            s.add_argument("--threads", type=int)
            s.add_argument("--only", action="append", default=[])
    a = ap.parse_args(argv)
    overrides = ([f"resolution.dx={a.dx!r}"] if a.dx is not None else []) + a.set
    if not overrides and not a.no_overrides:
        overrides = None  # those the folder was planned with
    try:
        if a.command == "plan":
            p = plan(a.study, a.out, overrides)
            print(f"{p['name']}: {len(p['variants'])} variants planned in {p['dir']}")
            for v in p["variants"]:
                print(f"  {v['name']:<28} {v['particles']} particles  {v['command']}")
            return 0
        if a.command == "report":
            print(report(a.study, a.out, not a.no_pictures, overrides))
            return 0
        only = [x for o in a.only for x in o.split(",") if x]
        result = run(a.study, a.executor, a.address, a.out, a.jobs, a.threads, only,
                     not a.no_pictures, overrides=overrides)
        for name, state in result.items():
            print(f"{name}: {state}")
        print(os.path.join(folder(a.study, a.out), "report.md"))
        return 0 if all(s == "completed" for s in result.values()) else 1
    except KeyboardInterrupt:
        print("interrupted; the unfinished variants resume with the same command",
              file=sys.stderr)
        return 130
    except OilsphError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
