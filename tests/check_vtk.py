#!/usr/bin/python3
"""`shearcell export --vtk` read back with VTK's own reader (python3-vtk9): every .vtp has the
run's disk count and exactly the positions, velocities, spins and radii of its frame (read
with h5py through the zstd plugin), and the .pvd lists every file with its time.

usage: check_vtk.py SHEARCELL PLUGIN_DIR CONFIG
"""
import glob
import os
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

import numpy as np


def main(binary, plugin_dir, config):
    os.environ["HDF5_PLUGIN_PATH"] = plugin_dir
    import h5py
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

    failed = 0
    checks = 0

    def check(ok, what):
        nonlocal failed, checks
        checks += 1
        if not ok:
            failed += 1
            print("FAIL:", what)

    with tempfile.TemporaryDirectory() as tmp:
        run = os.path.join(tmp, "run")
        subprocess.run([binary, "run", config, "--out", run, "--until", "0.3", "--threads", "1"],
                       check=True, capture_output=True)
        out = os.path.join(tmp, "vtk")
        subprocess.run([binary, "export", run, "--vtk", out, "--every", "2"], check=True,
                       capture_output=True)
        pos, vel, spin, times = [], [], [], []
        for seg in sorted(glob.glob(os.path.join(run, "frames", "segment_*.h5"))):
            with h5py.File(seg, "r") as f:
                pos.append(f["position"][:])
                vel.append(f["velocity"][:])
                spin.append(f["spin"][:])
                times.append(f["time_s"][:, 0])
        pos, vel, spin, times = (np.concatenate(a) for a in (pos, vel, spin, times))
        with h5py.File(sorted(glob.glob(os.path.join(run, "checkpoints", "*.h5")))[0], "r") as f:
            radius = f["properties/radius"][:]
        files = sorted(glob.glob(os.path.join(out, "frame_*.vtp")))
        expected = list(range(0, len(times), 2))
        check(len(files) == len(expected), f"{len(files)} .vtp files, expected {len(expected)}")
        for vtp, frame in zip(files, expected):
            r = vtkXMLPolyDataReader()
            r.SetFileName(vtp)
            r.Update()
            poly = r.GetOutput()
            check(poly.GetNumberOfPoints() == len(radius), f"{vtp}: point count")
            p = vtk_to_numpy(poly.GetPoints().GetData())
            check(np.array_equal(p[:, :2], pos[frame]), f"{vtp}: positions")
            pd = poly.GetPointData()
            check(np.array_equal(vtk_to_numpy(pd.GetArray("velocity"))[:, :2], vel[frame]),
                  f"{vtp}: velocities")
            check(np.array_equal(vtk_to_numpy(pd.GetArray("spin")), spin[frame]), f"{vtp}: spins")
            check(np.array_equal(vtk_to_numpy(pd.GetArray("radius")), radius), f"{vtp}: radii")
            check(poly.GetNumberOfVerts() == len(radius), f"{vtp}: vertex cells")
            t = vtk_to_numpy(poly.GetFieldData().GetArray("TIME"))[0]
            check(t == times[frame], f"{vtp}: TIME {t} vs {times[frame]}")
        sets = ET.parse(os.path.join(out, "frames.pvd")).getroot().findall(".//DataSet")
        check([s.get("file") for s in sets] == [os.path.basename(f) for f in files], "pvd files")
        check(np.allclose([float(s.get("timestep")) for s in sets], times[expected], rtol=1e-9),
              "pvd times")
    print(f"vtk: {checks - failed} passed, {failed} failed")
    return 1 if failed or checks < 10 else 0


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    sys.exit(main(*sys.argv[1:]))
