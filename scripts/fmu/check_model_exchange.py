"""Model-exchange checks of dexhand FMUs that offer both interfaces
(`dexhand fmu build MODEL --interface both --controller pd --integrator rk4
--step 1e-4`), in fmpy.

Usage: check_model_exchange.py TOLERANCE FMU...

For each FMU (FMI 2.0 or 3.0):
1. a 1 s PD move (every set-point a third of the way from q0 to the farther
   stop) through fmpy's ModelExchange with CVode, and through an explicit
   RK4 written here on fmpy's low-level ME calls (fixed 0.2 ms step, the
   event indicators checked after every step), each within TOLERANCE rad of
   the co-simulation FMU (RK4 at the internal step it was built with: 10 µs
   in check_fmus.sh, where the torque's zero-order hold over a sub-step, first
   order in the step, is 2e-5 rad; at 0.1 ms it is 2e-4 rad), sampled every
   1 ms;
2. a move into a joint stop (the first coordinate's set-point 0.5 rad past
   its upper limit): a state event is recorded (CVode: the recorder's event
   rows; RK4: an indicator crossed zero), and q never passes the stop by more
   than 1e-6 rad (CVode locates the root) or the distance one RK4 step can
   travel past it (|q̇| h);
3. directional derivatives of the state derivatives with respect to every
   state and set-point input, at a state of the move, against central
   differences of GetDerivatives: |dd − fd| ≤ 1e-5 (|J|∞ + 1) per entry,
   J the column's finite difference (the differences' own error is ~1e-9
   relative at their step);
4. bad calls: a wrong number of states, an unknown value reference in a
   directional derivative and a call in the wrong mode raise fmpy's error
   (status fmiError), and the FMU logged a message naming the problem.
Prints one PASS/FAIL line per FMU; exit status 1 on any failure.
"""

import ctypes
import shutil
import sys

import numpy as np
import fmpy
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Model, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE
from fmpy.fmi3 import FMU3Model
from fmpy.logging import addLoggerProxy

DOUBLE_P = ctypes.POINTER(ctypes.c_double)
STEP = 2e-4
OUTPUT = 1e-3
STOP = 1.0
# The stop is reached within 0.2 s.
STOP_RUN = 0.4


def ptr(a):
    return a.ctypes.data_as(DOUBLE_P)


class Me:
    """A model-exchange instance through fmpy's low-level API, with the
    messages its logger received."""

    def __init__(self, path, md, unzipdir, start):
        self.md = md
        self.fmi3 = md.fmiVersion.startswith("3")
        self.messages = []
        kw = dict(unzipDirectory=unzipdir, modelIdentifier=md.modelExchange.modelIdentifier,
                  instanceName="me")
        if self.fmi3:
            self.fmu = FMU3Model(guid=md.guid, **kw)

            def log(env, status, category, message):
                self.messages.append(message.decode())
            self.fmu.instantiate(logMessage=log)
        else:
            self.fmu = FMU2Model(guid=md.guid, **kw)

            def log(env, name, status, category, message):
                self.messages.append(message.decode())
            callbacks = fmi2CallbackFunctions()
            callbacks.logger = fmi2CallbackLoggerTYPE(log)
            callbacks.allocateMemory = fmpy.fmi2.fmi2CallbackAllocateMemoryTYPE(fmpy.calloc)
            callbacks.freeMemory = fmpy.fmi2.fmi2CallbackFreeMemoryTYPE(fmpy.free)
            # The native proxy formats the variadic message, then calls `log`.
            addLoggerProxy(ctypes.byref(callbacks))
            self._callbacks = callbacks
            self.fmu.instantiate(callbacks=callbacks)
            self.fmu.setupExperiment(startTime=0.0)
        vrs = {v.name: v.valueReference for v in md.modelVariables}
        self.vr = vrs
        self.fmu.enterInitializationMode()
        self.set(start)
        self.fmu.exitInitializationMode()
        self.update()
        self.fmu.enterContinuousTimeMode()
        self.nx = md.numberOfContinuousStates
        self.nz = md.numberOfEventIndicators

    def set(self, values):
        names = list(values)
        vrs = [self.vr[n] for n in names]
        vals = [values[n] for n in names]
        if self.fmi3:
            self.fmu.setFloat64(vrs, vals)
        else:
            self.fmu.setReal(vrs, vals)

    def update(self):
        if self.fmi3:
            return self.fmu.updateDiscreteStates()
        return self.fmu.newDiscreteStates()

    def x(self):
        x = np.zeros(self.nx)
        self.fmu.getContinuousStates(ptr(x), self.nx)
        return x

    def dx(self, t, x):
        self.fmu.setTime(t)
        self.fmu.setContinuousStates(ptr(x), self.nx)
        dx = np.zeros(self.nx)
        if self.fmi3:
            self.fmu.getContinuousStateDerivatives(ptr(dx), self.nx)
        else:
            self.fmu.getDerivatives(ptr(dx), self.nx)
        return dx

    def z(self):
        z = np.zeros(self.nz)
        self.fmu.getEventIndicators(ptr(z), self.nz)
        return z

    def event(self, t):
        self.fmu.enterEventMode()
        self.update()
        self.fmu.enterContinuousTimeMode()

    def directional(self, unknowns, knowns, seed):
        if self.fmi3:
            return np.array(self.fmu.getDirectionalDerivative(unknowns, knowns, seed))
        return np.array(self.fmu.getDirectionalDerivative(unknowns, knowns, seed))

    def free(self):
        try:
            self.fmu.terminate()
        except Exception:
            pass
        self.fmu.freeInstance()


def rk4(me, stop=STOP):
    """Fixed-step RK4 on x = (q, q̇) from GetDerivatives, an event update
    whenever an indicator changes sign over a step; samples every OUTPUT.
    Returns times, states, the number of events and the largest |q̇| h."""
    x = me.x()
    t = 0.0
    z = me.z()
    times, states = [0.0], [x.copy()]
    events = 0
    per_output = int(round(OUTPUT / STEP))
    for k in range(int(round(stop / STEP))):
        h = STEP
        k1 = me.dx(t, x)
        k2 = me.dx(t + h / 2, x + h / 2 * k1)
        k3 = me.dx(t + h / 2, x + h / 2 * k2)
        k4 = me.dx(t + h, x + h * k3)
        x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        t = (k + 1) * h
        me.fmu.setTime(t)
        me.fmu.setContinuousStates(ptr(x), me.nx)
        z_new = me.z()
        if np.any((z > 0) & (z_new <= 0)):
            events += 1
            me.event(t)
            x = me.x()
            z_new = me.z()
        z = z_new
        if (k + 1) % per_output == 0:
            times.append(t)
            states.append(x.copy())
    return np.array(times), np.array(states), events


def coordinates(md):
    return [v.name[:-2] for v in md.modelVariables if v.name.endswith(".q") and v.causality == "output"]


def limits(md, names):
    lower, upper = [], []
    for n in names:
        for suffix, out in (("to_lower", lower), ("to_upper", upper)):
            v = next((v for v in md.modelVariables if v.name == f"{n}.{suffix}"), None)
            bound = float(v.description.split("joint stop ")[1].split(" ")[0]) if v else (
                -np.inf if suffix == "to_lower" else np.inf)
            out.append(bound)
    return np.array(lower), np.array(upper)


def q_of(result, names):
    return np.column_stack([result[f"{n}.q"] for n in names])


def check(path, tolerance):
    md = read_model_description(path, validate=True)
    problems = []
    if md.modelExchange is None or md.coSimulation is None:
        return [f"{path}: not an FMU with both interfaces"]
    names = coordinates(md)
    start = {v.name: v.start for v in md.modelVariables}
    q0 = np.array([float(start[f"{n}.q0"]) for n in names])
    lower, upper = limits(md, names)
    far = np.where(upper - q0 >= q0 - lower, upper, lower)
    target = q0 + (far - q0) / 3.0
    inputs = {f"{n}.q_ref": float(t) for n, t in zip(names, target)}
    outputs = [f"{n}.q" for n in names]
    unzipdir = extract(path)
    try:
        cs = fmpy.simulate_fmu(unzipdir, model_description=md, fmi_type="CoSimulation",
                               start_values=inputs, stop_time=STOP, output_interval=OUTPUT,
                               output=outputs)
        t_cs, q_cs = cs["time"], q_of(cs, names)
        cv = fmpy.simulate_fmu(unzipdir, model_description=md, fmi_type="ModelExchange",
                               solver="CVode", relative_tolerance=1e-9, start_values=inputs,
                               stop_time=STOP, output_interval=OUTPUT, output=outputs)
        q_cv = np.column_stack([np.interp(t_cs, cv["time"], cv[o]) for o in outputs])
        err_cv = np.abs(q_cv - q_cs).max()
        me = Me(path, md, unzipdir, inputs)
        t_rk, x_rk, _ = rk4(me)
        n = len(names)
        q_rk = np.column_stack([np.interp(t_cs, t_rk, x_rk[:, i]) for i in range(n)])
        err_rk = np.abs(q_rk - q_cs).max()
        moved = np.abs(q_cs[-1] - q0).max()
        for label, err in (("CVode", err_cv), ("RK4", err_rk)):
            if not err <= tolerance:
                problems.append(f"ME {label} vs CS: max |dq| {err:.3e} rad > {tolerance}")
        if moved < 0.05:
            problems.append(f"the move moved only {moved:.3e} rad")

        # Directional derivatives at the state after the move.
        x_star = me.x()
        knowns = [me.vr[f"{c}.q"] for c in names] + [me.vr[f"{c}.qd"] for c in names] \
            + [me.vr[f"{c}.q_ref"] for c in names]
        unknowns = [me.vr[f"der({c}.q)"] for c in names] + [me.vr[f"der({c}.qd)"] for c in names]
        worst = 0.0
        for j, known in enumerate(knowns):
            dd = me.directional(unknowns, [known], [1.0])
            if j < 2 * n:
                hx = 1e-6 * (1.0 + abs(x_star[j]))
                xp, xm = x_star.copy(), x_star.copy()
                xp[j] += hx
                xm[j] -= hx
                fd = (me.dx(STOP, xp) - me.dx(STOP, xm)) / (2 * hx)
                me.dx(STOP, x_star)
            else:
                c = names[j - 2 * n]
                base = inputs[f"{c}.q_ref"]
                hx = 1e-6 * (1.0 + abs(base))
                me.set({f"{c}.q_ref": base + hx})
                fp = me.dx(STOP, x_star)
                me.set({f"{c}.q_ref": base - hx})
                fm = me.dx(STOP, x_star)
                me.set({f"{c}.q_ref": base})
                fd = (fp - fm) / (2 * hx)
            bound = 1e-5 * (np.abs(fd).max() + 1.0)
            worst = max(worst, np.abs(dd - fd).max() / bound)
        if not worst <= 1.0:
            problems.append(f"directional derivatives off central differences ({worst:.2f} of the bound)")

        me.free()

        # Bad calls, each on a fresh instance (a failed call leaves it in
        # error): an error status and a logged message naming the problem.
        bad = [
            ("wrong nx", lambda me: me.fmu.setContinuousStates(ptr(np.zeros(me.nx)), me.nx - 1),
             f"nx has {2 * n - 1} continuous states, expected {2 * n}"),
            ("unknown vr", lambda me: me.directional([10**6], [knowns[0]], [1.0]),
             "unknown value reference 1000000"),
            ("wrong mode", lambda me: me.update(), "not allowed in mode ContinuousTimeMode"),
        ]
        for label, call, expected in bad:
            me = Me(path, md, unzipdir, inputs)
            try:
                call(me)
                problems.append(f"bad call ({label}) returned OK")
            except fmpy.fmi1.FMICallException:
                if not any(expected in m for m in me.messages):
                    problems.append(f"bad call ({label}) logged {me.messages}, not '{expected}'")
            me.fmu.freeInstance()

        # A move into the upper stop of the first coordinate.
        stop_inputs = dict(inputs)
        stop_inputs[f"{names[0]}.q_ref"] = float(upper[0] + 0.5)
        cv = fmpy.simulate_fmu(unzipdir, model_description=md, fmi_type="ModelExchange",
                               solver="CVode", relative_tolerance=1e-9, start_values=stop_inputs,
                               stop_time=STOP_RUN, output_interval=OUTPUT, output=outputs)
        events_cv = int(np.sum(np.diff(cv["time"]) == 0.0))
        past_cv = (cv[f"{names[0]}.q"] - upper[0]).max()
        me = Me(path, md, unzipdir, stop_inputs)
        t_rk, x_rk, events_rk = rk4(me, STOP_RUN)
        me.free()
        speed = np.abs(x_rk[:, n]).max()
        past_rk = (x_rk[:, 0] - upper[0]).max()
        if events_cv < 1 or events_rk < 1:
            problems.append(f"no state event at the stop (CVode {events_cv}, RK4 {events_rk})")
        if not past_cv <= 1e-6:
            problems.append(f"CVode: q passed the stop by {past_cv:.3e} rad")
        if not past_rk <= speed * STEP + 1e-9:
            problems.append(f"RK4: q passed the stop by {past_rk:.3e} rad > |qd| h = {speed * STEP:.3e}")
        summary = (f"ME vs CS max |dq|: CVode {err_cv:.2e}, RK4 {err_rk:.2e} rad (move {moved:.2f} rad); "
                   f"stop: {events_cv} CVode / {events_rk} RK4 events, past by {max(past_cv, 0):.1e} / "
                   f"{max(past_rk, 0):.1e} rad; directional {worst:.2e} of bound")
    finally:
        shutil.rmtree(unzipdir, ignore_errors=True)
    return problems, summary


def main():
    tolerance = float(sys.argv[1])
    failed = False
    for path in sys.argv[2:]:
        try:
            problems, summary = check(path, tolerance)
        except Exception as e:  # an FMU that crashes fmpy fails its check
            problems, summary = [f"{type(e).__name__}: {e}"], ""
        name = path.rsplit("/", 1)[-1]
        if problems:
            failed = True
            print(f"{name}: FAIL {'; '.join(problems)}")
        else:
            print(f"{name}: PASS {summary}")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
