"""The ParaView GUI under X (Xvfb): 'BVH Volume' chosen, screenshot of the GUI.

Starts `paraview -dr --script=GuiScreenshot.py`, waits for the script's
marker file, lets the GUI repaint, grabs the whole X screen (libX11 through
ctypes: no extra tools needed) into gui_screenshot.png, and checks that the
render view shows the volume. Run with a Python that has numpy and VTK.
"""
import argparse
import ctypes
import ctypes.util
import os
import subprocess
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bvhv_pvtest as T  # noqa: E402

p = argparse.ArgumentParser()
p.add_argument("--paraview", default="paraview")
p.add_argument("--plugin", required=True)
p.add_argument("--data", required=True)
p.add_argument("--out", required=True)
p.add_argument("--settle", type=float, default=8.0, help="seconds to let the GUI repaint")
args = p.parse_args()
os.makedirs(args.out, exist_ok=True)
here = os.path.dirname(os.path.abspath(__file__))
marker = os.path.join(args.out, "gui_ready.txt")
if os.path.exists(marker):
    os.remove(marker)
c = T.Checker()


class XImage(ctypes.Structure):
    _fields_ = [("width", ctypes.c_int), ("height", ctypes.c_int), ("xoffset", ctypes.c_int),
                ("format", ctypes.c_int), ("data", ctypes.POINTER(ctypes.c_ubyte)),
                ("byte_order", ctypes.c_int), ("bitmap_unit", ctypes.c_int),
                ("bitmap_bit_order", ctypes.c_int), ("bitmap_pad", ctypes.c_int),
                ("depth", ctypes.c_int), ("bytes_per_line", ctypes.c_int),
                ("bits_per_pixel", ctypes.c_int)]


def grab_screen():
    """The X root window as an (h, w, 3) uint8 array (24/32-bit TrueColor)."""
    x11 = ctypes.cdll.LoadLibrary(ctypes.util.find_library("X11") or "libX11.so.6")
    x11.XOpenDisplay.restype = ctypes.c_void_p
    x11.XDefaultRootWindow.restype = ctypes.c_ulong
    x11.XDefaultRootWindow.argtypes = [ctypes.c_void_p]
    x11.XDisplayWidth.argtypes = x11.XDisplayHeight.argtypes = [ctypes.c_void_p, ctypes.c_int]
    x11.XGetImage.restype = ctypes.POINTER(XImage)
    x11.XGetImage.argtypes = [ctypes.c_void_p, ctypes.c_ulong, ctypes.c_int, ctypes.c_int,
                              ctypes.c_uint, ctypes.c_uint, ctypes.c_ulong, ctypes.c_int]
    x11.XDestroyImage = None  # a macro; the memory is freed with the process
    x11.XCloseDisplay.argtypes = [ctypes.c_void_p]
    display = x11.XOpenDisplay(None)
    if not display:
        raise RuntimeError("cannot open X display %s" % os.environ.get("DISPLAY"))
    root = x11.XDefaultRootWindow(display)
    w, h = x11.XDisplayWidth(display, 0), x11.XDisplayHeight(display, 0)
    image = x11.XGetImage(display, root, 0, 0, w, h, 0xFFFFFFFF, 2)  # ZPixmap
    im = image.contents
    raw = np.ctypeslib.as_array(im.data, shape=(im.height * im.bytes_per_line,)).copy()
    x11.XCloseDisplay(display)
    bpp = im.bits_per_pixel // 8
    rows = raw.reshape(im.height, im.bytes_per_line)[:, :im.width * bpp]
    pixels = rows.reshape(im.height, im.width, bpp)
    return np.ascontiguousarray(pixels[:, :, 2::-1] if bpp >= 3 else pixels)  # BGRX -> RGB


env = dict(os.environ)
env.update(BVHV_PLUGIN=args.plugin, BVHV_DATA_DIR=args.data, BVHV_TEST_OUT=args.out)
log = open(os.path.join(args.out, "paraview_gui.log"), "w")
gui = subprocess.Popen([args.paraview, "--dr", "-geometry", "1600x1200+0+0", "--script=" + os.path.join(here, "GuiScreenshot.py")],
                       env=env, stdout=log, stderr=subprocess.STDOUT)
try:
    t0 = time.time()
    while not os.path.exists(marker) and gui.poll() is None and time.time() - t0 < 180:
        time.sleep(0.5)
    c.check(os.path.exists(marker), "the GUI ran the script (%.0f s)" % (time.time() - t0))
    report = open(marker).read() if os.path.exists(marker) else ""
    print(report, flush=True)
    c.check("representation: BVH Volume" in report.replace("'", "") and report.rstrip().endswith("ok"),
            "'BVH Volume' chosen in the GUI session")
    time.sleep(args.settle)
    shot = grab_screen()
    path = os.path.join(args.out, "gui_screenshot.png")
    T.save_png(shot, path)
    print("screenshot: %s (%dx%d)" % (path, shot.shape[1], shot.shape[0]), flush=True)
    c.check(shot.std() > 10, "the screenshot shows a GUI, not a blank screen (std %.1f)" % shot.std())
    view = os.path.join(args.out, "gui_renderview.png")
    if os.path.exists(view):
        c.check(T.nonblack(T.read_png(view)) > 0.05 or T.read_png(view).std() > 10,
                "the GUI's render view shows the volume")
finally:
    gui.terminate()
    try:
        gui.wait(timeout=20)
    except subprocess.TimeoutExpired:
        gui.kill()
    log.close()
c.finish()
