"""Every shipped scene's outputs, read by the tools the field uses.

For each scenes/*.dmp: a copy of the scene with one more sensor (the
position of every particle at every step) runs a few steps with a frame at
every step in every format; then
* ASE reads trajectory.xyz (`ase.io.read(..., index=":")`): the frame count,
  `pbc`, the cell and the frame times against the scene, the positions
  against the sensor's CSV, velocities, forces and masses consistent, image
  flags that make the path continuous on periodic axes;
* ASE reads trajectory.lammpstrj (`format="lammps-dump-text"`, `units="si"`):
  the same frames, `pbc` and positions;
* meshio reads every .vtu that trajectory.pvd lists: positions equal to the
  sensor's, bit for bit, and the point data (velocity, force, type, id,
  image, each declared property);
* numpy reads every signal's .npy: equal, bit for bit, to its CSV, whose
  columns are named by group path.

Usage: python read_trajectories.py DMP_BINARY [SCENES_DIR]. Prints one line
per scene and a count; exits 1 if any failed.
"""

import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

import ase.io
import ase.units
import meshio
import numpy as np

STEPS = 3
SENSOR = "interop_positions"


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise AssertionError(f"{' '.join(cmd)} exited {p.returncode}:\n{p.stderr}")
    return p.stdout


def close(a, b, rel, what):
    a, b = np.asarray(a, float), np.asarray(b, float)
    if a.shape != b.shape:
        raise AssertionError(f"{what}: shape {a.shape} vs {b.shape}")
    scale = max(np.abs(b).max(initial=0.0), 1e-300)
    err = np.abs(a - b).max(initial=0.0)
    if not err <= rel * scale:
        raise AssertionError(f"{what}: differs by {err:g} (scale {scale:g})")


def check_scene(dmp, scene, work):
    name = os.path.splitext(os.path.basename(scene))[0]
    model = json.loads(run([dmp, "model", scene]))
    sc = model["scene"]
    dim, dt = sc["dimension"], sc["timestep"]
    n = len(model["particles"]["kind"])
    props = [c["name"] for c in model["particles"]["properties"]]
    types = [t["name"] for t in model["types"]]
    # The same scene with a sensor of every position at every step.
    copy = os.path.join(work, "scenes", os.path.basename(scene))
    with open(copy, "a") as f:
        f.write(
            f"\nsensor {SENSOR} {{ record position; of all; component all; every {dt!r} s }}\n"
        )
    out = os.path.join(work, "out", name)
    # The copy hashes differently from the scene, so a network file the
    # scene names (trained on the scene) would be refused: run without it.
    run([dmp, "run", copy, "--steps", str(STEPS), "--trajectory-every", "1",
         "--format", "xyz,dump,vtu,csv,npy", "--out", out, "--quiet", "--untrained"])
    frames = STEPS + 1

    # The sensor: positions in m, by frame.
    csv_path = os.path.join(out, "signals", f"{SENSOR}.csv")
    with open(csv_path) as f:
        header = f.readline().strip().split(",")
    table = np.loadtxt(csv_path, delimiter=",", skiprows=1, ndmin=2)
    assert table.shape == (frames, 1 + dim * n), f"sensor table {table.shape}"
    times = table[:, 0]
    sensed = table[:, 1:].reshape(frames, n, dim)
    # Columns named by group path: unique, one per particle and axis.
    cols = header[1:]
    assert header[0] == "time" and len(set(cols)) == len(cols), "CSV columns not unique"
    for i in range(n):
        for k, axis in enumerate("xyz"[:dim]):
            c = cols[i * dim + k]
            assert c.endswith("." + axis) and "[" in c, f"column {c!r} is not PATH[i].{axis}"

    # Every signal's .npy equals its CSV.
    sig_dir = os.path.join(out, "signals")
    for file in sorted(os.listdir(sig_dir)):
        if file.endswith(".csv"):
            base = os.path.join(sig_dir, file[:-4])
            a = np.load(base + ".npy")
            with open(base + ".csv") as f:
                width = len(f.readline().split(","))
                empty = not f.read().strip()
            if empty:
                assert a.shape == (0, width), f"{file}: empty signal as {a.shape}"
                continue
            b = np.loadtxt(base + ".csv", delimiter=",", skiprows=1, ndmin=2)
            assert a.dtype == np.float64 and np.array_equal(a, b, equal_nan=True), f"{file}: npy != csv"

    # The box as ASE should see it.
    axes = sc["axes"]
    pbc = [k < dim and axes[k]["boundary"] == "periodic" for k in range(3)]
    length = np.zeros(3)
    origin = np.zeros(3)
    for k in range(dim):
        lo, hi = axes[k]["lo"], axes[k]["hi"]
        if lo is not None and hi is not None:
            length[k] = (hi - lo) * 1e10
            origin[k] = lo * 1e10

    # Extended XYZ through ASE.
    xyz = ase.io.read(os.path.join(out, "trajectory.xyz"), index=":")
    assert len(xyz) == frames, f"xyz: {len(xyz)} frames, expected {frames}"
    for f, atoms in enumerate(xyz):
        assert len(atoms) == n
        assert list(atoms.pbc) == pbc, f"pbc {atoms.pbc} vs {pbc}"
        close(np.diag(atoms.cell[:]), length, 1e-14, "cell")
        assert np.count_nonzero(atoms.cell[:] - np.diag(np.diag(atoms.cell[:]))) == 0
        assert atoms.info["length_unit"] == "Angstrom" and atoms.info["Step"] == f
        if length.any():
            close(atoms.info["Origin"], origin, 1e-14, "origin")
        else:
            assert "Origin" not in atoms.info and not atoms.cell.any()
        close(atoms.info["Time"], times[f] * 1e15, 1e-14, "time")
        pos = atoms.get_positions()
        close(pos[:, :dim] * 1e-10, sensed[f], 1e-14, f"xyz positions, frame {f}")
        if dim == 2:
            assert not pos[:, 2].any()
        if f == 0:
            assert list(atoms.arrays["dmp_type"]) == [types[k] for k in model["particles"]["kind"]]
        m = atoms.get_masses()
        moving = m > 0
        v_fs = atoms.arrays["velo"]
        close(atoms.get_momenta()[moving] / m[moving, None] * ase.units.fs, v_fs[moving], 1e-12, "velocities")
        assert atoms.get_forces().shape == (n, 3)
        for p in props:
            assert p in atoms.arrays or "dmp_" + p in atoms.arrays, f"property {p}"
    # Image flags: the unwrapped path moves less than half a box per step.
    images = np.array([a.arrays["image"] for a in xyz])
    assert not images[0].any(), "image flags at step 0"
    unwrapped = np.array([a.get_positions() for a in xyz]) + images * length
    for k in range(3):
        if pbc[k]:
            assert np.abs(np.diff(unwrapped[:, :, k], axis=0)).max(initial=0) < length[k] / 2

    # The LAMMPS dump through ASE.
    dump = ase.io.read(os.path.join(out, "trajectory.lammpstrj"), format="lammps-dump-text",
                       index=":", units="si")
    assert len(dump) == frames, f"dump: {len(dump)} frames"
    for f, atoms in enumerate(dump):
        assert list(atoms.pbc) == pbc, f"dump pbc {atoms.pbc}"
        assert atoms.info["timestep"] == f
        close(atoms.get_positions()[:, :dim], xyz[f].get_positions()[:, :dim], 1e-14, "dump positions")
        for k in range(3):
            if pbc[k]:
                close(atoms.cell[k, k], length[k], 1e-14, "dump box")

    # VTK through meshio.
    pvd = ET.parse(os.path.join(out, "trajectory.pvd")).getroot()
    sets = pvd.findall("./Collection/DataSet")
    assert len(sets) == frames, f"pvd lists {len(sets)} frames"
    for f, ds in enumerate(sets):
        assert float(ds.get("timestep")) == times[f]
        mesh = meshio.read(os.path.join(out, ds.get("file")))
        assert mesh.points.shape == (n, 3)
        assert np.array_equal(mesh.points[:, :dim], sensed[f]), f"vtu positions, frame {f}"
        pd = mesh.point_data
        for key, shape in [("velocity", (n, 3)), ("force", (n, 3)), ("image", (n, 3)),
                           ("type", (n,)), ("id", (n,)), ("mass", (n,)), ("radius", (n,))]:
            assert pd[key].shape == shape, f"vtu {key} {pd[key].shape}"
        assert np.array_equal(pd["id"], np.arange(1, n + 1))
        assert np.array_equal(pd["image"], xyz[f].arrays["image"])
        assert [types[t - 1] for t in pd["type"]] == list(xyz[f].arrays["dmp_type"])
        close(pd["velocity"] * 1e-5, xyz[f].arrays["velo"], 1e-14, "vtu velocities")
        for p in props:
            assert p in pd or "dmp_" + p in pd, f"vtu property {p}"
        assert sum(len(c.data) for c in mesh.cells) == n
    return n


def main():
    dmp = os.path.abspath(sys.argv[1])
    scenes_dir = os.path.abspath(sys.argv[2] if len(sys.argv) > 2 else "scenes")
    work = tempfile.mkdtemp(prefix="dmp-interop-")
    passed, failed = 0, 0
    try:
        shutil.copytree(scenes_dir, os.path.join(work, "scenes"))
        scenes = sorted(f for f in os.listdir(scenes_dir) if f.endswith(".dmp"))
        for s in scenes:
            t0 = time.monotonic()
            try:
                n = check_scene(dmp, os.path.join(work, "scenes", s), work)
                passed += 1
                print(f"ok     {s}: {n} particles, {STEPS + 1} frames ({time.monotonic() - t0:.1f} s)")
            except Exception as e:  # noqa: BLE001 - every failure is reported
                failed += 1
                print(f"FAILED {s}: {type(e).__name__}: {e}")
    finally:
        shutil.rmtree(work, ignore_errors=True)
    total = passed + failed
    if failed:
        print(f"interop: {failed} of {total} scenes FAILED")
    else:
        print(f"interop: all {total} scenes read by ASE, meshio and numpy")
    sys.exit(1 if failed or not passed else 0)


if __name__ == "__main__":
    main()
