#!/usr/bin/python3
"""h5py and h5dump read shearcell's checkpoints and frames without shearcell's code,
through the project's zstd plugin (HDF5_PLUGIN_PATH). Usage: SHEARCELL PLUGIN_DIR CONFIG"""
import os
import subprocess
import sys
import tempfile

shearcell, plugin_dir, config = sys.argv[1:4]
os.environ["HDF5_PLUGIN_PATH"] = plugin_dir
import h5py  # noqa: E402  (after HDF5_PLUGIN_PATH is set)
import numpy as np  # noqa: E402

failures = 0


def check(ok, what):
    global failures
    print(("ok   " if ok else "FAIL ") + what)
    failures += 0 if ok else 1


with tempfile.TemporaryDirectory() as tmp:
    run = os.path.join(tmp, "run")
    subprocess.run([shearcell, "run", config, "--out", run, "--until", "0.3"], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    ckpts = sorted(os.listdir(os.path.join(run, "checkpoints")))
    path = os.path.join(run, "checkpoints", ckpts[-1])
    with h5py.File(path, "r") as f:
        check(f.attrs["format"] == b"shearcell-checkpoint", "checkpoint format attribute")
        check(int(f.attrs["format_version"]) == 1, "checkpoint format version 1")
        n = f["properties/kind"].shape[0]
        check(n > 500, f"{n} disks")
        for name, shape in [("state/disks/position", (n, 2)), ("state/disks/velocity", (n, 2)),
                            ("state/disks/force", (n, 2)), ("state/disks/angle", (n,)),
                            ("state/disks/spin", (n,)), ("state/disks/torque", (n,)),
                            ("properties/radius", (n,)), ("properties/mass", (n,))]:
            data = f[name][...]
            check(data.shape == shape and data.dtype == np.float64, f"{name} {data.shape} {data.dtype}")
            check(bool(np.all(np.isfinite(data))), f"{name} finite")
        check(32015 in [f["state/disks/position"].id.get_create_plist().get_filter(k)[0]
                        for k in range(f["state/disks/position"].id.get_create_plist().get_nfilters())],
              "position is zstd-compressed (filter 32015)")
        r = np.hypot(*f["state/disks/position"][...].T)
        check(float(r.max()) < 0.21, "disks inside the prepared ring")
        check(b"[walls]" in f["config"][...].tobytes(), "resolved config stored")
        check(b"run_started" in f["events"][...].tobytes(), "event log stored")
        for key in ["step", "time_s", "phase", "rng"]:
            check(key in f["state"].attrs, f"state attribute {key}")
    frames = sorted(os.listdir(os.path.join(run, "frames")))
    with h5py.File(os.path.join(run, "frames", frames[0]), "r") as f:
        k = f["step"].shape[0]
        check(f["position"].shape == (k, n, 2), f"frame positions {f['position'].shape}")
        check(f["spin"].shape == (k, n), f"frame spins {f['spin'].shape}")
        check(f["state_hash"].dtype == np.uint64, "frame state hashes")
        check(f["mechanics"].shape == (k, 9), f"frame mechanics {f['mechanics'].shape}")
        check(f["mechanics"].attrs["columns"].split(",")[0] == "wheel_torque_Nm"
              if isinstance(f["mechanics"].attrs["columns"], str)
              else f["mechanics"].attrs["columns"].decode().split(",")[0] == "wheel_torque_Nm",
              "frame mechanics columns named")
    dump = subprocess.run(["h5dump", "-d", "/state/disks/spin", "-c", "4", path],
                          capture_output=True, text=True, env=os.environ)
    check(dump.returncode == 0 and "DATASET \"/state/disks/spin\"" in dump.stdout, "h5dump reads a dataset")
    header = subprocess.run(["h5dump", "-H", "-p", path], capture_output=True, text=True, env=os.environ)
    check(header.returncode == 0 and "\"position\"" in header.stdout and "32015" in header.stdout,
          "h5dump -H -p shows the structure and the zstd filter")

print(f"{failures} failed")
sys.exit(1 if failures else 0)
