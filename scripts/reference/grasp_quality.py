#!/usr/bin/env python3
"""Independent grasp-quality references for hand-control, computed by numpy
and scipy.spatial.ConvexHull (the qhull library through scipy).

Run from the repository root:

    python3 -m venv .venv && .venv/bin/pip install numpy==2.4.6 scipy==1.17.1
    .venv/bin/python scripts/reference/grasp_quality.py

It writes hand-control/tests/fixtures/grasp_quality.json. For each contact
set it builds the primitive wrenches with the conventions of
hand_control::grasp (documented in `dexhand grasp-quality --help`):

- unit inward normal n; t1 = normalise(n x e), e the world axis with the
  smallest |n_k| (first on ties), t2 = n x t1;
- edge j of contact i: e_ij = n_i + mu (cos th_j t1_i + sin th_j t2_i),
  th_j = 2 pi j / m (unit normal force);
- wrench [e; lam (p x e)] for a point contact, and the two wrenches
  [e; lam (p x e + s gamma n)], s = +1 then -1, for a soft finger;
- lam = 1 / max_i |p_i| unless given (1 when every p_i = 0).

A set with fewer than 7 wrenches or of affine rank < 6 (singular values of
the centred 6 x N matrix above 1e-9 sigma_max) is degenerate: not force
closure, epsilon = 0, volume = 0. Otherwise ConvexHull (options Qx Qt, the
scipy default in 6-D) gives the facets a.x + c = 0 (|a| = 1, outward);
epsilon = min(-c) when it exceeds 1e-10 max_j |w_j| (force closure), else 0;
volume = hull.volume. min_vertex_norm is the smallest |w| over the hull's
vertices, an upper bound on epsilon. load_resistance_down is the largest s
with -s w_hat in the hull for the unit load w_hat = [0, 0, -1, 0, 0, 0] (a
weight along -z through the origin), by scipy.optimize.linprog: maximise s
subject to sum_j a_j w_j + s w_hat = 0, sum_j a_j = 1, a >= 0 (0 unless
force closure).
"""

import json
import os

import numpy as np
import scipy
from scipy.optimize import linprog
from scipy.spatial import ConvexHull

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
OUT = os.path.join(ROOT, "hand-control", "tests", "fixtures", "grasp_quality.json")

RANK_TOLERANCE = 1e-9
INTERIOR_TOLERANCE = 1e-10


def tangent_basis(n):
    axis = 0
    for k in (1, 2):
        if abs(n[k]) < abs(n[axis]):
            axis = k
    e = np.zeros(3)
    e[axis] = 1.0
    t1 = np.cross(n, e)
    t1 /= np.linalg.norm(t1)
    return t1, np.cross(n, t1)


def primitive_wrenches(contacts, mu, edges, torque_scale):
    if torque_scale is None:
        reach = max(np.linalg.norm(c["position"]) for c in contacts)
        torque_scale = 1.0 / reach if reach > 0 else 1.0
    wrenches = []
    for c in contacts:
        p = np.array(c["position"], dtype=float)
        n = np.array(c["normal"], dtype=float)
        n /= np.linalg.norm(n)
        t1, t2 = tangent_basis(n)
        gamma = c.get("torsional_friction")
        for j in range(edges):
            th = 2.0 * np.pi * j / edges
            e = n + mu * (np.cos(th) * t1 + np.sin(th) * t2)
            moments = [np.zeros(3)] if gamma is None else [gamma * n, -gamma * n]
            for m in moments:
                wrenches.append(np.concatenate([e, torque_scale * (np.cross(p, e) + m)]))
    return np.array(wrenches), torque_scale


def quality(wrenches):
    n = len(wrenches)
    centred = wrenches - wrenches.mean(axis=0)
    s = np.linalg.svd(centred.T, compute_uv=False)
    rank = int(np.sum(s > RANK_TOLERANCE * s.max())) if s.max() > 0 else 0
    if n < 7 or rank < 6:
        return dict(force_closure=False, epsilon=0.0, volume=0.0, rank=rank,
                    facets=0, min_vertex_norm=None)
    hull = ConvexHull(wrenches)
    nearest = float(np.min(-hull.equations[:, -1]))
    scale = float(np.max(np.linalg.norm(wrenches, axis=1)))
    closure = nearest > INTERIOR_TOLERANCE * scale
    return dict(
        force_closure=bool(closure),
        epsilon=nearest if closure else 0.0,
        volume=float(hull.volume),
        rank=rank,
        facets=int(len(hull.simplices)),
        min_vertex_norm=float(np.min(np.linalg.norm(wrenches[hull.vertices], axis=1))),
    )


def load_resistance(wrenches, load):
    """max s with -s load in conv(wrenches) (an LP over the weights a)."""
    n = len(wrenches)
    cost = np.zeros(n + 1)
    cost[-1] = -1.0
    equality = np.zeros((7, n + 1))
    equality[:6, :n] = wrenches.T
    equality[:6, -1] = load
    equality[6, :n] = 1.0
    rhs = np.zeros(7)
    rhs[6] = 1.0
    result = linprog(cost, A_eq=equality, b_eq=rhs, bounds=[(0, None)] * (n + 1),
                     method="highs")
    assert result.status == 0, result.message
    return float(result.x[-1])


def point(p, n):
    return {"position": [float(x) for x in p], "normal": [float(x) for x in n]}


def soft(p, n, gamma):
    c = point(p, n)
    c["torsional_friction"] = gamma
    return c


def on_sphere(radius, directions):
    """Contacts at radius * d with inward normal -d."""
    out = []
    for d in directions:
        d = np.array(d, dtype=float)
        d /= np.linalg.norm(d)
        out.append(point(radius * d, -d))
    return out


def cases():
    equator = [[np.cos(a), np.sin(a), 0.0] for a in 2 * np.pi * np.arange(3) / 3]
    tetra = [[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]]
    box = [  # half extents 0.03 x 0.02 x 0.05
        point([0.03, 0.005, 0.01], [-1, 0, 0]),
        point([-0.03, -0.004, 0.012], [1, 0, 0]),
        point([0.01, 0.02, -0.02], [0, -1, 0]),
        point([-0.008, -0.02, -0.018], [0, 1, 0]),
    ]
    yield "sphere_three_equator", on_sphere(0.05, equator), 0.5, 8, None
    yield "sphere_four_tetrahedron", on_sphere(0.04, tetra), 0.3, 6, None
    yield "sphere_four_tetrahedron_high_friction", on_sphere(0.04, tetra), 0.8, 6, None
    yield "box_four_faces", box, 0.6, 8, None
    yield "box_four_faces_torque_scale_10", box, 0.6, 8, 10.0
    yield "antipodal_two_points", on_sphere(0.05, [[1, 0, 0], [-1, 0, 0]]), 0.5, 8, None
    yield "antipodal_two_soft_fingers", [
        soft([0.05, 0, 0], [-1, 0, 0], 0.01),
        soft([-0.05, 0, 0], [1, 0, 0], 0.01),
    ], 0.5, 8, None
    yield "three_on_top_no_closure", on_sphere(
        0.05, [[0.3, 0, 1], [-0.15, 0.26, 1], [-0.15, -0.26, 1]]), 0.2, 8, None
    yield "too_few_wrenches", on_sphere(0.05, [[1, 0, 0], [-1, 0, 0]]), 0.4, 3, None
    rng = np.random.default_rng(9009)
    for k, m in [(3, 4), (4, 6), (5, 8), (3, 8)]:
        directions = rng.normal(size=(k, 3))
        radii = rng.uniform(0.02, 0.06, size=k)
        contacts = []
        for d, r in zip(directions, radii):
            d /= np.linalg.norm(d)
            tilt = rng.normal(scale=0.2, size=3)
            contacts.append(point(r * d, -d + tilt))
        mu = float(rng.uniform(0.2, 0.9))
        yield f"random_{k}_contacts_{m}_edges", contacts, mu, m, None
    directions = rng.normal(size=(6, 3))
    contacts = [soft(0.04 * d / np.linalg.norm(d), -d, 0.01) for d in directions]
    yield "random_6_soft_fingers_16_edges", contacts, 0.5, 16, None


def main():
    records = []
    for name, contacts, mu, edges, torque_scale in cases():
        wrenches, lam = primitive_wrenches(contacts, mu, edges, torque_scale)
        record = dict(name=name, contacts=contacts, mu=mu, edges=edges,
                      torque_scale_given=torque_scale, torque_scale=lam,
                      wrench_count=int(len(wrenches)))
        record.update(quality(wrenches))
        down = np.array([0.0, 0.0, -1.0, 0.0, 0.0, 0.0])
        record["load_resistance_down"] = (
            load_resistance(wrenches, down) if record["force_closure"] else 0.0)
        records.append(record)
        print(f"{name:42s} closure={record['force_closure']!s:5s} "
              f"eps={record['epsilon']:.6e} vol={record['volume']:.6e} rank={record['rank']}")
    fixture = dict(
        generator="scripts/reference/grasp_quality.py",
        numpy=np.__version__,
        scipy=scipy.__version__,
        cases=records,
    )
    with open(OUT, "w") as f:
        json.dump(fixture, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
