#!/usr/bin/python3
"""Convert the registry-shipped volumes of shared/DATA.md into files VTK reads.

Conversion uses only the standard library and numpy (run it with Debian's
/usr/bin/python3, which has python3-numpy).  The optional `verify` command
loads every output with VTK's readers (import vtk: ParaView's VTK 9.2 when
python3-paraview is installed, or VTK 9.1 with PYTHONPATH/LD_LIBRARY_PATH into
.deps/vtk91) and checks dims / scalar type / range / spacing against DATA.md.

Commands:
  convert_data.py inv3 Cranium.inv3 out.mha         InVesalius project -> .mha
  convert_data.py npz stent.npz out.mha [--key K]   numpy array (z,y,x) -> .mha
  convert_data.py vti frog_tissues.vti out.mha      VTK XML image data -> .mha
  convert_data.py info file.mha                     print a .mha header summary
  convert_data.py verify DATA_DIR                   check every file (needs vtk)

MetaImage output is a single uncompressed file: a text header ending with
`ElementDataFile = LOCAL`, then the voxels, x fastest (numpy C order z,y,x).
"""

import base64
import os
import plistlib
import re
import sys
import tarfile
import xml.etree.ElementTree as ET
import zlib

import numpy as np

MET_TYPES = {
    np.dtype("uint8"): "MET_UCHAR",
    np.dtype("int8"): "MET_CHAR",
    np.dtype("uint16"): "MET_USHORT",
    np.dtype("int16"): "MET_SHORT",
    np.dtype("uint32"): "MET_UINT",
    np.dtype("int32"): "MET_INT",
    np.dtype("float32"): "MET_FLOAT",
    np.dtype("float64"): "MET_DOUBLE",
}
MET_TO_DTYPE = {v: k for k, v in MET_TYPES.items()}


def _fmt(v):
    return repr(float(v)) if not float(v).is_integer() else str(int(v))


def write_mha(path, arr_zyx, spacing_xyz=(1.0, 1.0, 1.0), origin_xyz=(0.0, 0.0, 0.0)):
    """Write a 3D array in C order (z, y, x) as an uncompressed single-file .mha."""
    arr = np.ascontiguousarray(arr_zyx)
    if arr.ndim != 3:
        raise ValueError("need a 3D array, got shape %r" % (arr.shape,))
    dt = arr.dtype.newbyteorder("<") if arr.dtype.byteorder == ">" else arr.dtype
    arr = arr.astype(dt.newbyteorder("="), copy=False)
    if sys.byteorder != "little":
        arr = arr.byteswap()
    met = MET_TYPES[np.dtype(arr.dtype.str.lstrip("<>=|"))]
    nz, ny, nx = arr.shape
    header = (
        "ObjectType = Image\n"
        "NDims = 3\n"
        "BinaryData = True\n"
        "BinaryDataByteOrderMSB = False\n"
        "CompressedData = False\n"
        "TransformMatrix = 1 0 0 0 1 0 0 0 1\n"
        "Offset = %s\n"
        "CenterOfRotation = 0 0 0\n"
        "ElementSpacing = %s\n"
        "DimSize = %d %d %d\n"
        "ElementType = %s\n"
        "ElementDataFile = LOCAL\n"
    ) % (
        " ".join(_fmt(v) for v in origin_xyz),
        " ".join(_fmt(v) for v in spacing_xyz),
        nx, ny, nz, met,
    )
    tmp = path + ".tmp"
    with open(tmp, "wb") as f:
        f.write(header.encode("ascii"))
        f.write(arr.tobytes(order="C"))
    os.replace(tmp, path)


def read_mha(path):
    """Minimal reader for the files write_mha writes (for `info`)."""
    with open(path, "rb") as f:
        data = f.read()
    hdr = {}
    pos = 0
    while True:
        end = data.index(b"\n", pos)
        line = data[pos:end].decode("ascii").strip()
        pos = end + 1
        k, _, v = line.partition("=")
        hdr[k.strip()] = v.strip()
        if k.strip() == "ElementDataFile":
            break
    dims = [int(v) for v in hdr["DimSize"].split()]
    dt = MET_TO_DTYPE[hdr["ElementType"]].newbyteorder("<")
    n = dims[0] * dims[1] * dims[2]
    arr = np.frombuffer(data, dtype=dt, count=n, offset=pos).reshape(dims[::-1])
    return hdr, arr


# ---------------------------------------------------------------- InVesalius
def convert_inv3(src, dst):
    """Cranium.inv3: gzip tar with main.plist + matrix.dat (raw int16, C order z,y,x)."""
    with tarfile.open(src, "r:*") as tar:
        members = {os.path.basename(m.name): m for m in tar.getmembers() if m.isfile()}
        plist = plistlib.loads(tar.extractfile(members["main.plist"]).read())
        mat = plist["matrix"]
        shape = tuple(int(s) for s in mat["shape"])  # (z, y, x)
        dtype = np.dtype(mat.get("dtype", "int16")).newbyteorder("<")
        raw = tar.extractfile(members[os.path.basename(mat.get("filename", "matrix.dat"))]).read()
    n = int(np.prod(shape))
    if len(raw) < n * dtype.itemsize:
        raise ValueError("matrix.dat has %d bytes, shape %r needs %d" % (len(raw), shape, n * dtype.itemsize))
    if len(raw) != n * dtype.itemsize:
        print("convert_data: note: matrix.dat has %d extra bytes (ignored)" % (len(raw) - n * dtype.itemsize))
    arr = np.frombuffer(raw, dtype=dtype, count=n).reshape(shape)
    spacing = [float(s) for s in plist.get("spacing", (1.0, 1.0, 1.0))]  # (x, y, z)
    write_mha(dst, arr, spacing)
    return arr, spacing


# ---------------------------------------------------------------- numpy npz
def convert_npz(src, dst, key="arr_0", spacing=(1.0, 1.0, 1.0)):
    with np.load(src) as z:
        arr = np.asarray(z[key])
    if arr.ndim != 3:
        raise ValueError("%s[%s] has shape %r, need 3D (z,y,x)" % (src, key, arr.shape))
    write_mha(dst, arr, spacing)
    return arr, spacing


# ---------------------------------------------------------------- VTK XML .vti
VTK_XML_TYPES = {
    "Int8": "i1", "UInt8": "u1", "Int16": "i2", "UInt16": "u2",
    "Int32": "i4", "UInt32": "u4", "Int64": "i8", "UInt64": "u8",
    "Float32": "f4", "Float64": "f8",
    "Char": "i1", "UnsignedChar": "u1", "Short": "i2", "UnsignedShort": "u2",
    "Int": "i4", "UnsignedInt": "u4", "Float": "f4", "Double": "f8",
}


def _vtk_decode(payload, is_b64, compressed, header_dt):
    """Decode one VTK XML binary block (inline base64, or appended base64/raw).

    Returns (bytes, bytes_consumed_in_raw_payload)."""
    hsize = header_dt.itemsize

    def take(buf, off, n):
        if len(buf) - off < n:
            raise ValueError("truncated VTK XML binary data")
        return buf[off:off + n], off + n

    if not compressed:
        if is_b64:
            buf = base64.b64decode(payload)
            nbytes = int(np.frombuffer(buf[:hsize], header_dt)[0])
            return buf[hsize:hsize + nbytes], None
        nbytes = int(np.frombuffer(payload[:hsize], header_dt)[0])
        return payload[hsize:hsize + nbytes], hsize + nbytes

    # compressed: header [nblocks, blocksize, lastblocksize, csize_0..n-1]
    if is_b64:
        # header and data are base64-encoded separately (header first)
        nb = int(np.frombuffer(base64.b64decode(payload[:((3 * hsize + 2) // 3) * 4])[:hsize], header_dt)[0])
        hlen = (3 + nb) * hsize
        henc = ((hlen + 2) // 3) * 4
        head = np.frombuffer(base64.b64decode(payload[:henc])[:hlen], header_dt)
        body = base64.b64decode(payload[henc:])
        used = None
    else:
        nb = int(np.frombuffer(payload[:hsize], header_dt)[0])
        hlen = (3 + nb) * hsize
        head = np.frombuffer(payload[:hlen], header_dt)
        body = payload[hlen:]
    csizes = [int(c) for c in head[3:3 + nb]]
    out = []
    off = 0
    for c in csizes:
        blk, off = take(body, off, c)
        out.append(zlib.decompress(blk))
    if not is_b64:
        used = hlen + off
    return b"".join(out), used


def read_vti(src):
    """Read a VTK XML ImageData file (inline binary/ascii or appended), pure numpy.

    Returns (array z,y,x, spacing xyz, origin xyz, array name)."""
    with open(src, "rb") as f:
        data = f.read()
    appended = b""
    m = re.search(rb"<AppendedData[^>]*>", data)
    xml_bytes = data
    app_encoding = None
    if m:
        enc = re.search(rb'encoding="(\w+)"', m.group(0))
        app_encoding = enc.group(1).decode() if enc else "raw"
        start = data.index(b"_", m.end()) + 1
        end = data.rfind(b"</AppendedData>")
        appended = data[start:end]
        xml_bytes = data[:m.start()] + b"</VTKFile>\n"
    root = ET.fromstring(xml_bytes)
    if root.get("type") != "ImageData":
        raise ValueError("%s is not ImageData" % src)
    bo = "<" if root.get("byte_order", "LittleEndian") == "LittleEndian" else ">"
    header_dt = np.dtype(bo + VTK_XML_TYPES[root.get("header_type", "UInt32")])
    compressor = root.get("compressor", "")
    if compressor and compressor != "vtkZLibDataCompressor":
        raise ValueError("unsupported compressor %s" % compressor)
    img = root.find("ImageData")
    ext = [int(v) for v in img.get("WholeExtent").split()]
    spacing = [float(v) for v in img.get("Spacing", "1 1 1").split()]
    origin = [float(v) for v in img.get("Origin", "0 0 0").split()]
    direction = img.get("Direction")
    if direction and [float(v) for v in direction.split()] != [1, 0, 0, 0, 1, 0, 0, 0, 1]:
        print("convert_data: warning: non-identity Direction ignored: %s" % direction)
    dims = (ext[1] - ext[0] + 1, ext[3] - ext[2] + 1, ext[5] - ext[4] + 1)
    pieces = img.findall("Piece")
    if len(pieces) != 1:
        raise ValueError("only single-piece .vti supported")
    pd = pieces[0].find("PointData")
    name = pd.get("Scalars")
    arrays = pd.findall("DataArray")
    da = next((a for a in arrays if a.get("Name") == name), arrays[0])
    name = da.get("Name")
    ncomp = int(da.get("NumberOfComponents", "1"))
    dt = np.dtype(bo + VTK_XML_TYPES[da.get("type")])
    fmt = da.get("format")
    if fmt == "ascii":
        arr = np.array(da.text.split(), dtype=dt)
    elif fmt == "binary":
        raw, _ = _vtk_decode("".join(da.text.split()).encode(), True, bool(compressor), header_dt)
        arr = np.frombuffer(raw, dtype=dt)
    elif fmt == "appended":
        off = int(da.get("offset", "0"))
        is_b64 = app_encoding == "base64"
        payload = appended[off:]
        if is_b64:
            # each appended base64 block ends where the next array's offset begins;
            # decode greedily (base64 ignores nothing, so cut at the next offset)
            offs = sorted(int(a.get("offset")) for a in root.iter("DataArray") if a.get("format") == "appended")
            nxt = [o for o in offs if o > off]
            payload = appended[off:nxt[0]] if nxt else appended[off:]
            payload = payload.strip()
        raw, _ = _vtk_decode(payload, is_b64, bool(compressor), header_dt)
        arr = np.frombuffer(raw, dtype=dt)
    else:
        raise ValueError("unsupported DataArray format %s" % fmt)
    n = dims[0] * dims[1] * dims[2] * ncomp
    if arr.size != n:
        raise ValueError("array %s has %d values, extent needs %d" % (name, arr.size, n))
    shape = (dims[2], dims[1], dims[0]) + ((ncomp,) if ncomp > 1 else ())
    return arr.reshape(shape), spacing, origin, name


def convert_vti(src, dst):
    arr, spacing, origin, _ = read_vti(src)
    if arr.ndim != 3:
        raise ValueError("only single-component scalars supported")
    write_mha(dst, arr, spacing, origin)
    return arr, spacing


# ---------------------------------------------------------------- verify
# file: (reader, dims, vtk type, (min, max) or None, spacing or None)
EXPECTED = {
    "ch2.nii.gz": ("nifti", (181, 217, 181), "unsigned char", None, (1, 1, 1)),
    "ch2better.nii.gz": ("nifti", (301, 370, 316), "unsigned char", None, (0.5, 0.5, 0.5)),
    "aal.nii.gz": ("nifti", (181, 217, 181), "unsigned char", (0, 116), (1, 1, 1)),
    "inia19-t1-brain.nii.gz": ("nifti", (168, 206, 128), "float", None, (0.5, 0.5, 0.5)),
    "mni152_2009a.nii.gz": ("nifti", (197, 233, 189), "unsigned char", None, (1, 1, 1)),
    "frog_tissues.vti": ("vti", (500, 470, 136), "unsigned char", (0, 29), (1, 1, 1.5)),
    "frog.mha": ("mha", (500, 470, 136), "unsigned char", (0, 29), (1, 1, 1.5)),
    "lung1_image.nrrd": ("nrrd", (512, 512, 48), "short", None, (0.5703125, 0.5703125, 5)),
    "lung2_image.nrrd": ("nrrd", (512, 512, 61), "short", None, None),
    "cthead.mha": ("mha", (256, 256, 108), "short", (-1024, None), (0.9570312, 0.9570312, 1.5)),
    "stent.mha": ("mha", (128, 128, 256), "short", None, (1, 1, 1)),
}


def verify(data_dir):
    # Lazy imports: conversion itself needs numpy only.  Import the reader
    # modules one by one, NOT `import vtk`: that loads vtkIOMPIImage, whose
    # object factory turns vtkNrrdReader() into vtkPNrrdReader, which fails
    # with "No MPI Controller available" (Debian's VTK 9.1 and ParaView's 9.2).
    import vtkmodules
    from vtkmodules.vtkCommonCore import vtkObject, vtkVersion
    from vtkmodules.vtkIOImage import vtkMetaImageReader, vtkNIFTIImageReader, vtkNrrdReader
    from vtkmodules.vtkIOXML import vtkXMLImageDataReader
    vtkObject.GlobalWarningDisplayOff()
    readers = {
        "nifti": vtkNIFTIImageReader,
        "vti": vtkXMLImageDataReader,
        "mha": vtkMetaImageReader,
        "nrrd": vtkNrrdReader,
    }
    print("verify with VTK %s (%s)" % (vtkVersion.GetVTKVersion(), os.path.dirname(vtkmodules.__file__)))
    row = "%-24s %-8s %-15s %-15s %-16s %-28s %8s  %s"
    print(row % ("file", "reader", "dims", "type", "range", "spacing", "MiB", "check"))
    bad = 0
    for name, (kind, dims, stype, rng, spacing) in EXPECTED.items():
        path = os.path.join(data_dir, name)
        if not os.path.exists(path):
            print(row % (name, kind, "-", "-", "-", "-", "-", "MISSING"))
            bad += 1
            continue
        r = readers[kind]()
        r.SetFileName(path)
        r.Update()
        img = r.GetOutput()
        d = tuple(img.GetDimensions())
        t = img.GetScalarTypeAsString() if img.GetPointData().GetScalars() else "-"
        lo, hi = img.GetScalarRange() if img.GetPointData().GetScalars() else (0, 0)
        sp = tuple(img.GetSpacing())
        problems = []
        if d != dims:
            problems.append("dims")
        if t != stype:
            problems.append("type")
        if rng is not None:
            if rng[0] is not None and lo != rng[0]:
                problems.append("min")
            if rng[1] is not None and hi != rng[1]:
                problems.append("max")
        if spacing is not None and any(abs(a - b) > 1e-5 for a, b in zip(sp, spacing)):
            problems.append("spacing")
        bad += bool(problems)
        print(row % (
            name, kind, "x".join(map(str, d)), t, "%g..%g" % (lo, hi),
            " ".join("%.7g" % s for s in sp), "%.1f" % (os.path.getsize(path) / 2**20),
            "ok" if not problems else "BAD: " + ",".join(problems)))
    return bad


def info(path):
    hdr, arr = read_mha(path)
    print("%s: DimSize %s %s spacing %s range %s..%s" % (
        path, hdr["DimSize"], hdr["ElementType"], hdr["ElementSpacing"], arr.min(), arr.max()))


def main(argv):
    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(argv) >= 2 else 2
    cmd = argv[1]
    if cmd == "verify":
        return 1 if verify(argv[2]) else 0
    if cmd == "info":
        for p in argv[2:]:
            info(p)
        return 0
    src, dst = argv[2], argv[3]
    if cmd == "inv3":
        arr, sp = convert_inv3(src, dst)
    elif cmd == "npz":
        key = argv[argv.index("--key") + 1] if "--key" in argv else "arr_0"
        arr, sp = convert_npz(src, dst, key)
    elif cmd == "vti":
        arr, sp = convert_vti(src, dst)
    else:
        print("unknown command %s" % cmd, file=sys.stderr)
        return 2
    print("convert_data: %s -> %s (dims %s, %s, range %s..%s, spacing %s)" % (
        src, dst, " ".join(map(str, arr.shape[::-1])), arr.dtype, arr.min(), arr.max(),
        " ".join("%.7g" % s for s in sp)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
