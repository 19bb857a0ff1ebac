#!/usr/bin/env python3
"""The (k_p, k_d) stability map of the seed finger's PD FMU, as a heat map.

    python python/examples/stability_map.py FMU [--workers 2] [--out map.png]

FMU is the seed finger with its PD controller and the explicit
semi-implicit Euler integrator:

    dexhand fmu build seed_finger --fmi 2 --controller pd --integrator euler --kp 1 --kd 0.01 -o seed_finger_pd.fmu

(uniform --kp/--kd give the FMU one tunable `kp` and `kd`, which the sweep
sets; the model-derived defaults are one `c.kp`, `c.kd` per coordinate)

The sweep (dexhand.sweep on a 2-process LocalCluster, or serially with
--workers 0) steps j2's reference to 0.5 rad for 1 s on a log grid of
k_p × k_d and colours each cell by the settling time of j2 (2 % band);
cells that never settle are grey, runs that blew up (a joint position or
velocity beyond ±1e3 rad, rad/s, or a failed step) are black. The table goes to the .parquet beside
the PNG. Needs matplotlib besides dexhand[sweep].
"""

import argparse
import pathlib

import numpy as np

from dexhand import sweep


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("fmu")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", default="stability_map.png")
    parser.add_argument("--cells", type=int, default=12, help="grid cells per axis")
    args = parser.parse_args()

    kp = np.logspace(-1, 7, args.cells)
    kd = np.logspace(-4, 0, args.cells)
    runs = sweep.grid(kp=list(kp), kd=list(kd), **{"j2.q_ref": [0.5]})
    out = pathlib.Path(args.out)
    frame = sweep.run(
        args.fmu, runs, output="j2.q", reference="j2.q_ref", stop_time=1.0,
        chunk_size=8, scheduler=args.workers or None, parquet=str(out.with_suffix(".parquet")),
    )

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    settling = frame["settling_time"].to_numpy().reshape(len(kp), len(kd))
    diverged = frame["diverged"].to_numpy().reshape(len(kp), len(kd))
    fig, ax = plt.subplots(figsize=(7, 5.5))
    image = ax.pcolormesh(kd, kp, np.ma.masked_invalid(np.where(diverged, np.nan, settling)),
                          shading="nearest", cmap="viridis")
    ax.pcolormesh(kd, kp, np.ma.masked_where(~(~diverged & np.isnan(settling)), np.ones_like(settling)),
                  shading="nearest", cmap="Greys", vmin=0, vmax=2)
    ax.pcolormesh(kd, kp, np.ma.masked_where(~diverged, np.ones_like(settling)),
                  shading="nearest", cmap="gray", vmin=1, vmax=2)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("k_d (N·m·s/rad)")
    ax.set_ylabel("k_p (N·m/rad)")
    ax.set_title("seed finger PD (semi-implicit Euler): settling time of j2 after its reference steps to 0.5 rad\n"
                 "grey: not settled in 1 s, black: diverged")
    fig.colorbar(image, ax=ax, label="settling time (s)")
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    print(f"{len(frame)} runs, {int(diverged.sum())} diverged; wrote {out}")


# The guard is required: the LocalCluster's worker processes import this
# script again, and must not start the sweep again (dexhand.sweep).
if __name__ == "__main__":
    main()
