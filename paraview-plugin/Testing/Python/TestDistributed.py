"""Distributed 'BVH Volume': mpirun pvbatch (1 and 2 ranks) and a 2-rank pvserver.

Run with a Python that has numpy and VTK (/usr/bin/python3 with
python3-paraview), under X (xvfb_run.sh): it starts the ParaView processes.

The volume is converted to an inline-binary .vti first: ParaView's MetaImage
reader reads the whole file on rank 0 (nothing to distribute), while the XML
image reader reads one sub-extent per rank, so ParaView splits the volume
across the ranks, each rank renders (and builds its skipping BVH for) its own
piece, and IceT composites the pieces in visibility order.

Checks: on 1 rank 'BVH Volume' equals 'Volume' within 2/255; with N ranks
'BVH Volume' with WholeVolumeLattice off equals 'Volume'; every rank reports
its own piece and its own BVH; the N-rank image against the 1-rank image is
printed (max and mean |diff|) for both, with ParaView's default FXAA on and
with FXAA off, and must not be worse for 'BVH Volume' than for 'Volume';
ParaView's own 'Volume' with BVHV_OVERRIDE_GPU_MAPPER=1 on N ranks equals
stock 'Volume' on N ranks, the override installed on every rank.
--strict requires the N-rank 'BVH Volume' image (whole-volume sample lattice,
WholeVolumeLattice on) to equal the 1-rank image within 2/255 with FXAA off.
With FXAA on the N-rank image of either representation differs from the
1-rank image along silhouettes (ParaView applies FXAA to the composited
N-rank image only); --strict-fxaa requires that bound too.
"""
import argparse
import os
import re
import socket
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bvhv_pvtest as T  # noqa: E402

p = argparse.ArgumentParser()
p.add_argument("--plugin", required=True)
p.add_argument("--data", required=True)
p.add_argument("--out", required=True)
p.add_argument("--volume", default="cthead.mha")
p.add_argument("--ranks", type=int, default=2)
p.add_argument("--pvbatch", default="pvbatch")
p.add_argument("--pvpython", default="pvpython")
p.add_argument("--pvserver", default="pvserver")
p.add_argument("--mpirun", default="mpirun")
p.add_argument("--no-pvserver", action="store_true")
p.add_argument("--strict", action="store_true",
               help="also require the N-rank 'BVH Volume' image to equal the 1-rank image "
                    "within 2/255 (FXAA off)")
p.add_argument("--strict-fxaa", action="store_true",
               help="also require it with ParaView's default FXAA on (fails: ParaView applies "
                    "FXAA to the N-rank image only)")
args = p.parse_args()
os.makedirs(args.out, exist_ok=True)
here = os.path.dirname(os.path.abspath(__file__))
render_script = os.path.join(here, "RenderVolume.py")
env = dict(os.environ)
env["PYTHONPATH"] = here + os.pathsep + env.get("PYTHONPATH", "")
# As root, Open MPI refuses to start without --allow-run-as-root; more ranks
# than cores need --oversubscribe.
mpi = [args.mpirun, "--oversubscribe"]
if os.geteuid() == 0:
    mpi.append("--allow-run-as-root")
c = T.Checker()

# 1. The volume as an inline-binary .vti (Debian's ParaView 5.11 cannot read
#    appended-mode XML).
from vtkmodules.vtkIOImage import vtkMetaImageReader  # noqa: E402
from vtkmodules.vtkIOXML import vtkXMLImageDataWriter  # noqa: E402
stem = os.path.splitext(args.volume)[0]
vti = os.path.join(args.out, stem + ".vti")
reader = vtkMetaImageReader()
reader.SetFileName(os.path.join(args.data, args.volume))
writer = vtkXMLImageDataWriter()
writer.SetFileName(vti)
writer.SetInputConnection(reader.GetOutputPort())
writer.SetDataModeToBinary()
writer.SetCompressorTypeToNone()
writer.Write()
whole = reader.GetOutput().GetExtent()
print("volume %s -> %s, extent %s" % (args.volume, vti, whole), flush=True)

RANK_LINE = re.compile(r"\[BVHVolume rank (\d+)/(\d+)\] renders (\d+) extent "
                       r"(-?\d+)-(-?\d+),(-?\d+)-(-?\d+),(-?\d+)-(-?\d+) skipping (\w+) "
                       r"region (\d+)x(\d+)x(\d+) regions (\d+) active (\d+) clusters (\d+) "
                       r"nodes (\d+) rebuild_ms ([0-9.eE+-]+)")


def parse_ranks(text):
    """The gathered per-rank lines (after 'per-rank statistics')."""
    ranks = {}
    tail = text.split("per-rank statistics (gathered):", 1)
    for m in RANK_LINE.finditer(tail[1] if len(tail) == 2 else ""):
        g = m.groups()
        ranks[int(g[0])] = dict(ranks=int(g[1]), extent=[int(x) for x in g[3:9]], skipping=g[9],
                                regions=int(g[13]), active=int(g[14]), clusters=int(g[15]),
                                nodes=int(g[16]), rebuild_ms=float(g[17]))
    return ranks


def run(cmd, label, timeout=300, check=True):
    t = time.time()
    proc = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          universal_newlines=True, timeout=timeout)
    text = proc.stdout
    with open(os.path.join(args.out, label + ".log"), "w") as f:
        f.write(text)
    print("--- %s (%.1f s, rc %d): %s" % (label, time.time() - t, proc.returncode, " ".join(cmd)),
          flush=True)
    for line in text.splitlines():
        if line.startswith(("data:", "image:", "statistics", "[BVHVolume", "per-rank", "override")):
            print("    " + line, flush=True)
    if check:
        c.check(proc.returncode == 0, "%s exits 0" % label)
    run.returncode = proc.returncode
    return text


def render_args(representation, image, extra=()):
    return [render_script, "--plugin", args.plugin, "--data", args.out, "--volume",
            os.path.basename(vti), "--representation", representation, "--out", args.out,
            "--image", image] + list(extra)


# 2. pvbatch with 1 and N ranks, both representations, with ParaView's
#    default view (FXAA on in 5.11) and with FXAA off. ParaView applies FXAA
#    to the N-rank (IceT) image but not to the 1-rank image (measured: on 1
#    rank FXAA on/off give the same pixels, on 2 ranks they differ by up to
#    94/255 along silhouettes), so the N-rank = 1-rank bound is a property of
#    the volume rendering only with FXAA off. "BVH Volume" with
#    WholeVolumeLattice off (each piece's rays start on its own box) must
#    render ParaView's own "Volume" exactly.
images, per_rank = {}, {}
N = args.ranks
runs = [(1, "BVH Volume", []), (N, "BVH Volume", []), (1, "Volume", []), (N, "Volume", []),
        (N, "BVH Volume", ["--lattice", "0"]),
        (1, "BVH Volume", ["--fxaa", "0"]), (N, "BVH Volume", ["--fxaa", "0"]),
        (1, "Volume", ["--fxaa", "0"]), (N, "Volume", ["--fxaa", "0"])]
for n, rep, extra in runs:
    tag = "np%d_%s%s" % (n, rep.replace(" ", ""), "".join(extra).replace("--", "_"))
    path = os.path.join(args.out, tag + ".png")
    if os.path.exists(path):
        os.remove(path)
    text = run(mpi + ["-np", str(n), args.pvbatch] + render_args(rep, path, extra), "pvbatch_" + tag)
    if os.path.exists(path):
        images[tag] = T.read_png(path)
    if rep == "BVH Volume" and not extra:
        per_rank[n] = parse_ranks(text)


def rank_diff(tagN, tag1, label):
    mx, mean, frac = T.diff(images[tagN], images[tag1])
    print("%d ranks vs 1 rank, %s: max |diff| %d/255, mean %.5f/255, %.3f%% of pixels"
          % (N, label, mx, mean, 100 * frac), flush=True)
    return mx, mean


bvhN, volN = "np%d_BVHVolume" % N, "np%d_Volume" % N
if all(("np%d_%s%s" % (n, r.replace(" ", ""), "".join(e).replace("--", "_"))) in images
       for n, r, e in runs):
    c.check(T.nonblack(images["np1_Volume"]) > 0.05, "the 1-rank image shows the volume")
    c.image_equal("1 rank: BVH Volume vs Volume", images["np1_BVHVolume"], images["np1_Volume"])
    c.image_equal("1 rank, FXAA off: BVH Volume vs Volume", images["np1_BVHVolume_fxaa0"],
                  images["np1_Volume_fxaa0"])
    c.image_equal("%d ranks: BVH Volume with WholeVolumeLattice off vs Volume" % N,
                  images[bvhN + "_lattice0"], images[volN])
    mx_b, mean_b = rank_diff(bvhN, "np1_BVHVolume", "BVH Volume (FXAA on, ParaView's default)")
    mx_v, mean_v = rank_diff(volN, "np1_Volume", "Volume (FXAA on, ParaView's default)")
    c.check(mx_b <= mx_v + T.MAX_ABS_DIFF and mean_b <= mean_v + 0.01,
            "%d-rank vs 1-rank difference of BVH Volume is no larger than ParaView's own Volume's"
            % N)
    rank_diff(volN + "_fxaa0", "np1_Volume_fxaa0", "Volume (FXAA off)")
    # The volume rendering itself: every rank samples the whole volume's ray
    # lattice (WholeVolumeLattice), so the composited image is the 1-rank one.
    if args.strict:
        c.image_equal("%d ranks vs 1 rank, BVH Volume, FXAA off (strict)" % N,
                      images[bvhN + "_fxaa0"], images["np1_BVHVolume_fxaa0"])
    else:
        rank_diff(bvhN + "_fxaa0", "np1_BVHVolume_fxaa0", "BVH Volume (FXAA off)")
    if args.strict_fxaa:
        c.image_equal("%d ranks vs 1 rank, BVH Volume, FXAA on (strict; ParaView's FXAA)" % N,
                      images[bvhN], images["np1_BVHVolume"])
else:
    c.check(False, "all pvbatch images were written")

# 2b. ParaView's own "Volume" with BVHV_OVERRIDE_GPU_MAPPER=1 on N ranks:
#     the plugin installs the factory override on every rank when it loads,
#     each rank's smart mapper renders its piece with vtkBVHVolumeMapper (the
#     stock piece rays: "Volume" knows no WholeVolumeLattice), and the
#     composited image is stock "Volume"'s on N ranks.
tag = "np%d_Volume_override" % N
path = os.path.join(args.out, tag + ".png")
if os.path.exists(path):
    os.remove(path)
env["BVHV_OVERRIDE_GPU_MAPPER"] = "1"
text = run(mpi + ["-np", str(N), args.pvbatch] + render_args("Volume", path), "pvbatch_" + tag)
del env["BVHV_OVERRIDE_GPU_MAPPER"]
# (Counted by the line's start: the ranks share one stderr.)
loads = text.count("BVHVolumePlugin: BVHV_OVERRIDE_GPU_MAPPER=1")
c.check(loads == N, "the override is installed on each of the %d ranks (%d load messages)"
        % (N, loads))
if os.environ.get("BVHV_PYTHON_PACKAGE_DIR"):
    c.check("override on rank 0: 1 vtkBVHVolumeMapper rendered, skipping [1]" in text,
            "rank 0's piece rendered by one skipping vtkBVHVolumeMapper")
if os.path.exists(path) and volN in images:
    c.image_equal("%d ranks: Volume with the override vs Volume" % N, T.read_png(path), images[volN])
else:
    c.check(False, "the override run wrote its image")

# 3. Every rank builds skipping for its own piece.
ranks = per_rank.get(N, {})
c.check(sorted(ranks) == list(range(N)), "%d ranks report statistics: %s" % (N, sorted(ranks)))
extents = [tuple(r["extent"]) for r in ranks.values()]
c.check(len(set(extents)) == len(extents) and all(e != tuple(whole) for e in extents),
        "each rank holds a different piece, none the whole volume: %s" % extents)
for k, r in sorted(ranks.items()):
    c.check(r["skipping"] == "on" and 0 < r["active"] < r["regions"] and r["clusters"] > 0,
            "rank %d: its own BVH over its piece (regions %d, active %d, clusters %d, nodes %d, "
            "rebuild %.3f ms)" % (k, r["regions"], r["active"], r["clusters"], r["nodes"],
                                   r["rebuild_ms"]))
one = per_rank.get(1, {}).get(0)
if one and ranks:
    c.check(sum(r["regions"] for r in ranks.values()) >= one["regions"],
            "the pieces' grids cover the 1-rank grid (%d regions on 1 rank, %s on %d)"
            % (one["regions"], [r["regions"] for _, r in sorted(ranks.items())], N))

# 4. pvserver with N ranks and a pvpython client.
NO_REMOTE = "require remote rendering which, however, is not available"


def pvserver_session(attempt):
    """One pvserver + client run; returns the client's output (None: no server)."""
    s = socket.socket()
    s.bind(("localhost", 0))
    port = s.getsockname()[1]
    s.close()
    log_path = os.path.join(args.out, "pvserver_%d.log" % attempt)
    log = open(log_path, "w")
    server = subprocess.Popen(mpi + ["-np", str(N), args.pvserver, "--server-port=%d" % port],
                              env=env, stdout=log, stderr=subprocess.STDOUT)
    try:
        ready = False
        for _ in range(300):
            time.sleep(0.1)
            with open(log_path) as f:
                if "Accepting connection" in f.read():
                    ready = True
                    break
            if server.poll() is not None:
                break
        if not ready:
            return None, -1
        path = os.path.join(args.out, "pvserver_np%d_BVHVolume.png" % N)
        if os.path.exists(path):
            os.remove(path)
        text = run([args.pvpython] + render_args(
            "BVH Volume", path, ["--connect", "localhost:%d" % port, "--plugin-remote"]),
            "pvserver_client_%d" % attempt, check=False)
        return text, run.returncode
    finally:
        try:
            server.wait(timeout=20)
        except subprocess.TimeoutExpired:
            server.terminate()
            server.wait(timeout=20)
        log.close()


if not args.no_pvserver:
    text, rc = pvserver_session(1)
    if text is None or rc != 0 or NO_REMOTE in text:
        # Seen on a busy machine before xvfb_run.sh used -noreset: a server
        # rank's X connection fails (the rank aborts, or ParaView falls back
        # to drawing the outline on the client). Not the plugin's doing; retry.
        print("NOTE: pvserver session failed (rc %s); retrying once" % rc, flush=True)
        text, rc = pvserver_session(2)
    c.check(text is not None, "%d-rank pvserver accepts connections" % N)
    c.check(rc == 0, "the pvpython client exits 0")
    if text is not None:
        c.check(NO_REMOTE not in text, "the pvserver renders (remote rendering available)")
        path = os.path.join(args.out, "pvserver_np%d_BVHVolume.png" % N)
        if os.path.exists(path) and bvhN in images:
            client = T.read_png(path)
            c.image_equal("pvserver (%d ranks) + pvpython client vs %d-rank pvbatch" % (N, N),
                          client, images[bvhN])
        sranks = parse_ranks(text)
        c.check(sorted(sranks) == list(range(N)) and
                [tuple(r["extent"]) for _, r in sorted(sranks.items())] ==
                [tuple(r["extent"]) for _, r in sorted(ranks.items())],
                "the client gets every server rank's statistics, same pieces as pvbatch")
        m = re.search(r"statistics \(data-server root\): skipping=(\d) .* regions=(\d+) "
                      r"active=(\d+)", text)
        c.check(m is not None and m.group(1) == "1" and bool(ranks) and
                int(m.group(2)) == ranks[0]["regions"] and int(m.group(3)) == ranks[0]["active"],
                "the client's statistics properties are the server's (rank 0), not the "
                "client's empty mapper")

c.finish()
