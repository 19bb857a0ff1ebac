"""Parameter sweeps of a dexhand FMU (a grid or a random sample of FMU
parameters and constant inputs, :func:`run`) and grasp trials of hand-sim
(models × objects × controllers × protocols × randomised trials,
:func:`grasps`), run serially or on dask.distributed.

The runs are cut into chunks; each chunk instantiates the FMU once (fmpy's
FMU2Slave) and resets it between its runs (fmpy's parameter-variation
pattern), so a chunk pays the FMU's loading once. ``run`` returns one
pandas DataFrame, a row per run in the order of ``runs``: the run's values
and the metrics of the watched output (settling time, overshoot, final
error, max torque, diverged, error). A run that diverges or fails is
reported in its row and does not stop the sweep. ``grasps`` cuts its
trials into chunks of one model, object, controller and protocol, each
planned once (hand-sim's planner for ``plan=True`` and the pick protocol),
and returns a row per trial (held, displacement, rotation, penetration,
the failed push); a trial that cannot run is reported in its row, bad
settings raise.

``scheduler`` says where the chunks run: ``None`` serially in this process
(no Dask imported); an int n a dask.distributed LocalCluster of n worker
processes made and closed by the call; a scheduler address (str, e.g.
``"tcp://host:8786"``); or any cluster object with a ``scheduler_address``
(a LocalCluster, a dask-jobqueue ``SLURMCluster``, …) or a Client. The
results do not depend on it. Needs fmpy, pandas (and dask[distributed]
with a scheduler, pyarrow for Parquet).

Dask starts its worker processes by spawning a fresh interpreter that
imports the calling script again, so a script that makes a LocalCluster
(``scheduler=n``) must run its sweep under the guard::

    if __name__ == "__main__":
        frame = sweep.run("seed_finger_pd.fmu", runs, output="j2.q",
                          reference="j2.q_ref", scheduler=2)

Without it the workers re-run the sweep while they start and fail; ``run``
then raises a ``RuntimeError`` saying so (instead of distributed's "Nanny
failed to start").
"""

from __future__ import annotations

import itertools
import math
import os
import shutil
import sys
import tempfile
from typing import Any, Dict, List, Mapping, Optional, Sequence, Union

import numpy as np

#: The keys of a run that are not FMU variables: the co-simulation
#: communication step (s) and the simulated time (s).
RUN_SETTINGS = ("communication_step", "stop_time")


def grid(**values: Sequence[float]) -> List[Dict[str, float]]:
    """Every combination of the given values, one dict per run, the last
    name varying fastest: ``grid(kp=[1, 2], kd=[0.1, 0.2])``."""
    names = list(values)
    return [dict(zip(names, combo)) for combo in itertools.product(*values.values())]


def random_sample(count: int, seed: int, **ranges: Sequence[float]) -> List[Dict[str, float]]:
    """``count`` runs with each value drawn uniformly from its (low, high)
    range (numpy's default_rng(seed))."""
    if count < 0:
        raise ValueError(f"count must be ≥ 0, got {count}")
    rng = np.random.default_rng(seed)
    draws = {name: rng.uniform(lo, hi, size=count) for name, (lo, hi) in ranges.items()}
    return [{name: float(draws[name][i]) for name in ranges} for i in range(count)]


def metrics(
    time: np.ndarray,
    y: np.ndarray,
    reference: float,
    torques: np.ndarray,
    band: float = 0.02,
) -> Dict[str, float]:
    """Step-response metrics of output ``y(t)`` towards ``reference`` from
    y(0): final error |y(T) − r|; overshoot max(0, max_t s (y − r)) / |r − y(0)|
    with s the sign of r − y(0) (0 for a zero step); settling time, the first
    t after which |y − r| ≤ band · |r − y(0)| holds to the end (NaN if it
    never settles); max torque max |τ| over all samples and joints."""
    step = reference - y[0]
    error = np.abs(y - reference)
    final_error = float(error[-1])
    if step == 0.0:
        overshoot = 0.0
        settled = error <= 0.0
    else:
        overshoot = float(max(0.0, np.max(np.sign(step) * (y - reference))) / abs(step))
        settled = error <= band * abs(step)
    # The last sample outside the band; settled from the next one on.
    outside = np.flatnonzero(~settled)
    if len(outside) == 0:
        settling_time = float(time[0])
    elif outside[-1] == len(time) - 1:
        settling_time = math.nan
    else:
        settling_time = float(time[outside[-1] + 1])
    return {
        "settling_time": settling_time,
        "overshoot": overshoot,
        "final_error": final_error,
        "max_torque": float(np.max(np.abs(torques))) if torques.size else 0.0,
    }


def _run_chunk(
    fmu_path: str,
    chunk: List[Dict[str, float]],
    output: str,
    reference: str,
    defaults: Dict[str, float],
    divergence_bound: float,
) -> List[Dict[str, Any]]:
    """Runs ``chunk`` on one FMU instance, reset between runs; one result
    row per run (the run's values first, then the metrics)."""
    from fmpy import extract, read_model_description  # type: ignore[import-untyped]
    from fmpy.fmi2 import FMU2Slave  # type: ignore[import-untyped]

    description = read_model_description(fmu_path)
    variables = {v.name: v for v in description.modelVariables}
    for name in (output, reference):
        if name not in variables:
            raise KeyError(f"the FMU has no variable `{name}`")
    torque_refs = [v.valueReference for v in description.modelVariables
                   if v.name.endswith(".tau_applied")]
    # The joint states watched for divergence (torques may be large by
    # choice: a big gain times the step is no instability).
    output_refs = [v.valueReference for v in description.modelVariables
                   if v.causality == "output" and v.type == "Real"
                   and v.name.endswith((".q", ".qd"))]
    unzipped = extract(fmu_path, unzipdir=tempfile.mkdtemp(prefix="dexhand-sweep-"))
    fmu = FMU2Slave(
        guid=description.guid,
        unzipDirectory=unzipped,
        modelIdentifier=description.coSimulation.modelIdentifier,
        instanceName="sweep",
    )
    rows = []
    try:
        fmu.instantiate()
        for values in chunk:
            settings = {**defaults, **values}
            row: Dict[str, Any] = dict(values)
            try:
                row.update(_one_run(fmu, variables, settings, output, reference, torque_refs,
                                    output_refs, divergence_bound))
            except Exception as failure:  # the FMU refused a value or a step
                row.update(settling_time=math.nan, overshoot=math.nan, final_error=math.nan,
                           max_torque=math.nan, diverged=True, error=str(failure))
            rows.append(row)
            try:
                fmu.reset()
            except Exception:
                # An FMU in its error state may refuse reset: start afresh.
                fmu.freeInstance()
                fmu = FMU2Slave(guid=description.guid, unzipDirectory=unzipped,
                                modelIdentifier=description.coSimulation.modelIdentifier,
                                instanceName="sweep")
                fmu.instantiate()
    finally:
        # Every run ends with a reset, which leaves the instance
        # instantiated: free it (terminate applies only to a running one).
        try:
            fmu.freeInstance()
        except Exception:
            pass
        shutil.rmtree(unzipped, ignore_errors=True)
    return rows


def _one_run(fmu, variables, settings, output, reference, torque_refs, output_refs,
             divergence_bound):
    """One run from t = 0: parameters and inputs set in initialisation,
    inputs held constant, fixed communication steps to stop_time; stopped
    as diverged at the first step after which a joint state output of the
    FMU (``*.q``, ``*.qd``) is not finite or beyond ±divergence_bound."""
    h = float(settings["communication_step"])
    steps = int(round(float(settings["stop_time"]) / h))
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    for name, value in settings.items():
        if name in RUN_SETTINGS:
            continue
        if name not in variables:
            raise KeyError(f"the FMU has no variable `{name}`")
        fmu.setReal([variables[name].valueReference], [float(value)])
    fmu.exitInitializationMode()
    out_ref = variables[output].valueReference
    r = fmu.getReal([variables[reference].valueReference])[0]
    time = np.empty(steps + 1)
    y = np.empty(steps + 1)
    torques = np.zeros((steps + 1, len(torque_refs)))
    time[0], y[0] = 0.0, fmu.getReal([out_ref])[0]
    torques[0] = fmu.getReal(torque_refs) if torque_refs else []
    for k in range(steps):
        fmu.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
        time[k + 1] = (k + 1) * h
        y[k + 1] = fmu.getReal([out_ref])[0]
        if torque_refs:
            torques[k + 1] = fmu.getReal(torque_refs)
        outputs = np.asarray(fmu.getReal(output_refs))
        bad = np.flatnonzero(~(np.abs(outputs) <= divergence_bound))
        if len(bad):
            name = next(n for n, v in variables.items() if v.valueReference == output_refs[bad[0]])
            result = metrics(time[: k + 2], y[: k + 2], r, torques[: k + 2])
            return {**result, "diverged": True,
                    "error": f"{name} = {outputs[bad[0]]:.3g} at t = {time[k + 1]:.4g} s"}
    return {**metrics(time, y, r, torques), "diverged": False, "error": ""}


def run(
    fmu: str,
    runs: Sequence[Mapping[str, float]],
    *,
    output: str,
    reference: str,
    stop_time: float = 1.0,
    communication_step: float = 1e-3,
    chunk_size: int = 16,
    scheduler: Any = None,
    parquet: Optional[str] = None,
    divergence_bound: float = 1e3,
):
    """Runs every entry of ``runs`` (FMU parameter and input values by
    name, plus optionally ``communication_step`` and ``stop_time``) on the
    FMU file ``fmu`` and returns a pandas DataFrame, a row per run in
    order: the run's values, then settling_time (s), overshoot (fraction of
    the step), final_error, max_torque (over the ``*.tau_applied``
    outputs), diverged (a failed step, or a joint state output ``*.q`` /
    ``*.qd`` not finite or beyond ±``divergence_bound``, rad or m and per s)
    and error (what failed, else ""). ``output`` is
    the watched variable, ``reference`` the variable holding its target
    (e.g. ``"j2.q"`` and ``"j2.q_ref"``). Written to ``parquet`` when given.
    See the module docstring for ``scheduler``."""
    import pandas as pd  # type: ignore[import-untyped]

    if chunk_size < 1:
        raise ValueError(f"chunk_size must be ≥ 1, got {chunk_size}")
    run_list: List[Dict[str, float]] = [dict(r) for r in runs]
    chunks = [run_list[i : i + chunk_size] for i in range(0, len(run_list), chunk_size)]
    defaults = {"communication_step": communication_step, "stop_time": stop_time}
    arguments = (output, reference, defaults, divergence_bound)
    if scheduler is None:
        rows = [row for chunk in chunks for row in _run_chunk(str(fmu), chunk, *arguments)]
    else:
        rows = _run_distributed(_run_chunk, [(str(fmu), chunk, *arguments) for chunk in chunks],
                                scheduler)
    frame = pd.DataFrame(rows)
    if parquet is not None:
        frame.to_parquet(parquet, index=False)
    return frame


#: The columns of a grasp sweep's rows, in order.
GRASP_COLUMNS = ("model", "object", "controller", "protocol", "seed", "trial", "held",
                 "displacement", "rotation_deg", "max_penetration", "failed_push",
                 "stiffness", "damping", "error")


def _grasp_chunk(
    model: str,
    object: str,
    controller: str,
    protocol: str,
    trials: List[int],
    settings: Dict[str, Any],
) -> List[Dict[str, Any]]:
    """The randomised grasp trials ``trials`` of one model, object,
    controller and protocol, planned once (dexhand's ``_grasp_trials``);
    one row per trial in GRASP_COLUMNS order."""
    from . import _native

    rows = _native._grasp_trials(model, object, trials, controller=controller,
                                 protocol=protocol, **settings)
    out = []
    for row in rows:
        row.update(model=model, object=object, controller=controller, protocol=protocol,
                   seed=settings["seed"])
        row.setdefault("stiffness", None)
        row.setdefault("damping", None)
        out.append({key: row[key] for key in GRASP_COLUMNS})
    return out


def _check_grasp_settings(models, objects, controllers, protocols, settings):
    """Raises dexhand's error for an unknown model, object, controller or
    protocol, or a bad setting, before any trial runs (no cluster is
    started for a sweep that would fail), by ``_grasp_trials`` with no
    trials: each model with the first object, each object with the first
    model, and each controller and protocol with the first model and a
    built-in object (so that each object file is read once)."""
    from . import _native

    if not (models and objects and controllers and protocols):
        return
    checks = ([(m, objects[0], controllers[0], protocols[0]) for m in models]
              + [(models[0], o, controllers[0], protocols[0]) for o in objects[1:]]
              + [(models[0], "rubber-ball", c, p) for c in controllers for p in protocols])
    for model, object, controller, protocol in checks:
        _native._grasp_trials(model, object, [], controller=controller, protocol=protocol,
                              **settings)


def grasps(
    models: Union[str, Sequence[str]],
    objects: Sequence[str],
    *,
    trials: Union[int, Sequence[int]] = 1,
    seed: Union[int, Sequence[int]] = 0,
    controllers: Sequence[str] = ("pd",),
    protocols: Sequence[str] = ("palm-up",),
    plan: bool = False,
    kp: float = 1.0,
    kd: float = 0.01,
    dt: float = 1e-3,
    target_force: float = 1.0,
    close_duration: Optional[float] = None,
    push_duration: float = 2.0,
    chunk_size: int = 4,
    scheduler: Any = None,
    parquet: Optional[str] = None,
):
    """Randomised grasp trials of hand-sim (``dexhand.grasp(model, object,
    trial=i, seed=seed, …)``, the trials of ``dexhand grasp-bench``) for
    every model (a built-in name or a hand file / URDF path) × object (an
    object spec, built-in name or ``mesh:`` file) × controller × protocol
    ("palm-up", "pick") × seed (an int or several) × trial index
    (``range(trials)`` for an int), and returns a pandas DataFrame, a row
    per trial in that order (the trial index varying fastest): model, object, controller, protocol, seed,
    trial, held, displacement (m), rotation_deg, max_penetration (m),
    failed_push (the first push lost, ``lift``/``hold`` under pick,
    ``error`` for a trial that could not run), stiffness and damping (the
    PD gains used) and error (why a trial could not run — a start
    overlapping the hand, a simulation that blew up, no plan — else "").
    The other settings are ``dexhand.grasp``'s. Trials of one model,
    object, controller, protocol and seed run in chunks of up to ``chunk_size``,
    each planned once; ``scheduler`` as for :func:`run` (the results do not
    depend on it). Bad settings (an unknown object or controller, a
    negative dt) raise dexhand's error. Written to ``parquet`` when given."""
    import pandas as pd  # type: ignore[import-untyped]

    if chunk_size < 1:
        raise ValueError(f"chunk_size must be ≥ 1, got {chunk_size}")
    model_list = [models] if isinstance(models, (str, os.PathLike)) else list(models)
    model_list = [os.fspath(m) for m in model_list]
    indices = list(range(trials)) if isinstance(trials, int) else [int(t) for t in trials]
    seeds = [seed] if isinstance(seed, int) else [int(s) for s in seed]
    settings: Dict[str, Any] = dict(plan=plan, kp=kp, kd=kd, dt=dt, target_force=target_force,
                                    close_duration=close_duration, push_duration=push_duration)
    chunks = [
        (model, object, controller, protocol, indices[i : i + chunk_size], {**settings, "seed": s})
        for model in model_list
        for object in objects
        for controller in controllers
        for protocol in protocols
        for s in seeds
        for i in range(0, len(indices), chunk_size)
    ]
    for s in seeds:
        _check_grasp_settings(model_list, list(objects), list(controllers), list(protocols),
                              {**settings, "seed": s})
    if scheduler is None:
        rows = [row for chunk in chunks for row in _grasp_chunk(*chunk)]
    else:
        rows = _run_distributed(_grasp_chunk, chunks, scheduler)
    frame = pd.DataFrame(rows, columns=list(GRASP_COLUMNS))
    if parquet is not None:
        frame.to_parquet(parquet, index=False)
    return frame


def _missing_main_guard() -> RuntimeError:
    """The error for a LocalCluster started from a script's top level."""
    script = getattr(sys.modules.get("__main__"), "__file__", None) or "the script"
    return RuntimeError(
        f"sweep.run(scheduler=n) starts worker processes that import {script} again, and "
        "its top level started the sweep again in them. Put the sweep under the guard\n\n"
        '    if __name__ == "__main__":\n'
        "        frame = sweep.run(...)\n\n"
        "(see the dexhand.sweep module docstring), or pass scheduler=None to run serially."
    )


def _in_spawned_main() -> bool:
    """True inside a worker process's import of the parent's script
    (multiprocessing's spawn imports it as ``__mp_main__``)."""
    main = sys.modules.get("__main__")
    return getattr(main, "__name__", None) == "__mp_main__"


def _local_cluster(workers: int):
    """A LocalCluster of ``workers`` single-threaded processes; a start
    that fails because the script has no ``__main__`` guard raises
    :func:`_missing_main_guard`'s error."""
    from dask.distributed import LocalCluster

    if _in_spawned_main():
        # A worker importing the unguarded script: stop here, the parent
        # reports it.
        raise _missing_main_guard()
    try:
        return LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                            dashboard_address=None)
    except Exception as e:
        script = getattr(sys.modules.get("__main__"), "__file__", None)
        if "Nanny failed to start" in repr(e) and script and os.path.isfile(script):
            raise _missing_main_guard() from e
        raise


def _run_distributed(function, argument_lists, scheduler):
    """``function(*arguments)`` for each entry of ``argument_lists`` on
    dask.distributed, each returning a list of rows; the rows in order. A
    cluster made here is closed on the way out, also when interrupted (its
    futures cancelled first), so no worker process outlives the call."""
    from dask.distributed import Client

    own_cluster = None
    if isinstance(scheduler, Client):
        client, own_client = scheduler, False
    else:
        if isinstance(scheduler, int) and not isinstance(scheduler, bool):
            own_cluster = _local_cluster(scheduler)
            target = own_cluster
        else:
            target = scheduler
        client, own_client = Client(target), True
    futures = []
    try:
        futures = client.map(function, *zip(*argument_lists), pure=False) if argument_lists else []
        return [row for chunk_rows in client.gather(futures) for row in chunk_rows]
    except BaseException:
        client.cancel(futures)
        raise
    finally:
        if own_client:
            client.close()
        if own_cluster is not None:
            own_cluster.close()
