"""Importing bvhvolume into a Python whose VTK is another version raises a clear
ImportError instead of crashing the interpreter (two VTKs in one process).

Run by the VTK 9.1 build (a private VTK prefix) with PYTHONPATH holding only
the build's package, so that /usr/bin/python3 imports the system's VTK
(ParaView's 9.2): the versions differ. Also checks that the matching VTK
(BVHV_MATCHING_PYTHONPATH) imports cleanly.
"""
import os
import subprocess
import sys

package_dir = os.environ["BVHV_PACKAGE_DIR"]
matching = os.environ["BVHV_MATCHING_PYTHONPATH"]
code = "import bvhvolume; print('imported', bvhvolume.vtkBVHVolumeMapper().GetClassName())"


def run(pythonpath):
    env = dict(os.environ, PYTHONPATH=pythonpath)
    return subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                          timeout=300)


probe = subprocess.run([sys.executable, "-c",
                        "from vtkmodules.vtkCommonCore import vtkVersion as v; print(v.GetVTKVersion())"],
                       env=dict(os.environ, PYTHONPATH=""), capture_output=True, text=True, timeout=300)
print("system VTK:", probe.stdout.strip() or probe.stderr.strip()[-200:])

bad = run(package_dir)
print("mismatch: rc", bad.returncode, "|", bad.stderr.strip().splitlines()[-1:] if bad.stderr else "")
assert bad.returncode == 1, "expected a Python exception (rc 1), got rc %d (%s)" % (
    bad.returncode, "a crash" if bad.returncode < 0 or bad.returncode > 128 else bad.stdout)
assert "ImportError" in bad.stderr and "built against VTK" in bad.stderr, bad.stderr[-400:]

good = run(package_dir + os.pathsep + matching)
print("matching: rc", good.returncode, good.stdout.strip())
assert good.returncode == 0 and "imported vtkBVHVolumeMapper" in good.stdout, good.stderr[-400:]
print("PASS")
