#!/usr/bin/env python3
"""Writes the reader test corpus (small files, checked in; run again only to change them).

good/: one tiny volume, value(x, y, z) = x + 10*y + 100*z on a 4 x 3 x 2 grid with spacing
       (0.5, 0.75, 2.0), in every format variant the readers support. tests/unit check that
       each decodes to exactly that; the fuzzers use them as seeds.
       Exceptions, as their docstrings say: good/dicomdir (a disc of two series, the second the
       fixture + 1000) and good/rtdose_1frame.dcm (one plane).
dicomdir/: the DICOMDIR fuzzer's seeds (dicomdirs()).
bad/:  broken files, one problem each; tests check the error message and exit code 3.
       EXPECTED maps each file to a fragment its error message must contain.
nodata/: the good volume as float with voxels that hold no data: NaN at NODATA_NAN, +inf and
       -inf at NODATA_INF; every other voxel as in good/.
colour/: colour DICOM slices (RGB interleaved and planar, YBR_FULL, JPEG baseline YBR_FULL_422,
       JPEG lossless RGB) of COLOUR_DIMS pixels, value (r, g, b) = colour_pixel(x, y); tests check
       the luminance vistf reads. Written by GDCM's gdcmimg/gdcmconv (libgdcm-tools) and, for
       the JPEG baseline one, Pillow (python3-pil); skipped with a message when they are missing.
Otherwise only the standard library: struct, zlib, gzip, base64.
"""
import base64, gzip, os, shutil, struct, subprocess, tempfile, zlib

HERE = os.path.dirname(os.path.abspath(__file__))
GOOD, BAD, COLOUR = os.path.join(HERE, "good"), os.path.join(HERE, "bad"), os.path.join(HERE, "colour")
NODATA = os.path.join(HERE, "nodata")
NODATA_NAN, NODATA_INF = (0, 13), (5, 23)  # voxel indices
DIMS, SPACING = (4, 3, 2), (0.5, 0.75, 2.0)
VALUES = [x + 10 * y + 100 * z for z in range(DIMS[2]) for y in range(DIMS[1]) for x in range(DIMS[0])]


def pack(fmt, vals, endian="<"):
    return struct.pack(endian + fmt * len(vals), *vals)


def write(folder, name, data):
    mode = "w" if isinstance(data, str) else "wb"
    with open(os.path.join(folder, name), mode) as f:
        f.write(data)


def gz(data):
    return gzip.compress(data, mtime=0)


def nifti_header(dims=DIMS, datatype=4, bitpix=16, spacing=SPACING, endian="<", magic=b"n+1\0",
                 vox_offset=352.0, slope=0.0, inter=0.0, sform=None):
    h = bytearray(348)
    struct.pack_into(endian + "i", h, 0, 348)
    dim = [len(dims)] + list(dims) + [1] * (7 - len(dims))
    struct.pack_into(endian + "8h", h, 40, *dim)
    struct.pack_into(endian + "hh", h, 70, datatype, bitpix)
    struct.pack_into(endian + "8f", h, 76, 1.0, *spacing, 1, 1, 1, 1)
    struct.pack_into(endian + "fff", h, 108, vox_offset, slope, inter)
    if sform:
        struct.pack_into(endian + "h", h, 254, 1)
        struct.pack_into(endian + "12f", h, 280, *sform)
    h[344:348] = magic
    return bytes(h) + b"\0\0\0\0"


def nifti2_header(dims=DIMS, datatype=4, bitpix=16, spacing=SPACING, endian="<", magic=b"n+2\0\r\n\032\n", vox_offset=544):
    h = bytearray(540)
    struct.pack_into(endian + "i", h, 0, 540)
    h[4:12] = magic
    struct.pack_into(endian + "hh", h, 12, datatype, bitpix)
    dim = [len(dims)] + list(dims) + [1] * (7 - len(dims))
    struct.pack_into(endian + "8q", h, 16, *dim)
    struct.pack_into(endian + "8d", h, 104, 1.0, *spacing, 1, 1, 1, 1)
    struct.pack_into(endian + "q", h, 168, vox_offset)
    return bytes(h) + b"\0\0\0\0"


MGH_TYPES = {"uchar": (0, "B"), "int": (1, "i"), "float": (3, "f"), "short": (4, "h")}


def mgh(kind="short", dims=DIMS, frames=1, version=1, good_ras=1, spacing=SPACING):
    """Frame f holds VALUES + 1000 f."""
    code, fmt = MGH_TYPES[kind]
    h = bytearray(284)
    struct.pack_into(">7i", h, 0, version, *dims, frames, code, 0)
    struct.pack_into(">h", h, 28, good_ras)
    struct.pack_into(">3f", h, 30, *spacing)
    struct.pack_into(">9f", h, 42, -1, 0, 0, 0, 0, -1, 0, 1, 0)  # LIA, as FreeSurfer's conformed volumes
    return bytes(h) + b"".join(pack(fmt, [v + 1000 * f for v in VALUES], ">") for f in range(frames))


def vti(array_xml, appended=b"", header_type="UInt32", compressor=True, byte_order="LittleEndian"):
    comp = ' compressor="vtkZLibDataCompressor"' if compressor else ""
    ext = "0 3 0 2 0 1"
    head = (f'<?xml version="1.0"?>\n<VTKFile type="ImageData" version="1.0" byte_order="{byte_order}" '
            f'header_type="{header_type}"{comp}>\n  <ImageData WholeExtent="{ext}" Origin="0 0 0" Spacing="0.5 0.75 2">\n'
            f'  <Piece Extent="{ext}">\n    <PointData Scalars="v">\n{array_xml}\n    </PointData>\n  </Piece>\n  </ImageData>\n')
    tail = b"</VTKFile>\n"
    if appended:
        return head.encode() + b'  <AppendedData encoding="raw">\n   _' + appended + b"\n  </AppendedData>\n" + tail
    return head.encode() + tail


def vti_blocks(data, hfmt="I", endian="<", block=64):
    blocks = [data[i:i + block] for i in range(0, len(data), block)]
    comp = [zlib.compress(b) for b in blocks]
    last = len(blocks[-1]) if len(blocks[-1]) != block else 0
    header = struct.pack(endian + hfmt * (3 + len(comp)), len(comp), block, last, *[len(c) for c in comp])
    return header, b"".join(comp)


def slc(values, rle=True, magic="11111"):
    head = f"{magic}\n4 3 2 8\n0.500000 0.750000 2.000000\n1 6 0 {1 if rle else 0}\n2 2 X".encode()
    icon = bytes(12)
    out = head + icon
    plane = DIMS[0] * DIMS[1]
    for z in range(DIMS[2]):
        s = bytes(values[z * plane:(z + 1) * plane])
        if not rle:
            out += s
            continue
        # literal run of the first half, then repeat runs for the rest, then a 0 terminator
        enc = bytes([0x80 | 6]) + s[:6]
        for v in s[6:]:
            enc += bytes([1, v])
        enc += b"\0"
        out += f"{len(enc)} X".encode() + enc
    return out


def good():
    os.makedirs(GOOD, exist_ok=True)
    i16 = pack("h", VALUES)
    # NIfTI: little and big endian, gzip, sform spacing, a .hdr/.img pair, rescale to f32
    write(GOOD, "le.nii", nifti_header() + i16)
    write(GOOD, "be.nii", nifti_header(endian=">") + pack("h", VALUES, ">"))
    write(GOOD, "gz.nii.gz", gz(nifti_header() + i16))
    write(GOOD, "sform.nii", nifti_header(spacing=(9, 9, 9), sform=(0, -0.75, 0, 1, 0.5, 0, 0, 2, 0, 0, 2.0, 3)) + i16)
    write(GOOD, "pair.hdr", nifti_header(magic=b"ni1\0", vox_offset=0.0)[:348])
    write(GOOD, "pair.img", i16)
    write(GOOD, "u8_f32.nii", nifti_header(datatype=16, bitpix=32) + pack("f", VALUES))
    # 4-D: two volumes, the second VALUES + 1000 (--frame 1)
    write(GOOD, "frames2.nii", nifti_header(dims=DIMS + (2,)) + i16 + pack("h", [v + 1000 for v in VALUES]))
    # Analyze 7.5: a NIfTI-1 header without magic, as pairs in both byte orders
    for endian, tag, data in (("<", "le", i16), (">", "be", pack("h", VALUES, ">"))):
        write(GOOD, f"analyze_{tag}.hdr", nifti_header(endian=endian, magic=b"\0\0\0\0", vox_offset=0.0)[:348])
        write(GOOD, f"analyze_{tag}.img", data)
    # NIfTI-2: both byte orders, gzip, a .hdr/.img pair
    write(GOOD, "n2_le.nii", nifti2_header() + i16)
    write(GOOD, "n2_be.nii", nifti2_header(endian=">") + pack("h", VALUES, ">"))
    write(GOOD, "n2_gz.nii.gz", gz(nifti2_header() + i16))
    write(GOOD, "n2_pair.hdr", nifti2_header(magic=b"ni2\0\r\n\032\n", vox_offset=0)[:540])
    write(GOOD, "n2_pair.img", i16)
    # FreeSurfer MGH in each datatype, MGZ, and a two-frame file (the first frame is read)
    for kind in MGH_TYPES:
        write(GOOD, f"mgh_{kind}.mgh", mgh(kind))
    write(GOOD, "mgz_short.mgz", gz(mgh("short")))
    write(GOOD, "mgh_frames.mgh", mgh("float", frames=2))
    nrrd_head = "NRRD0004\n# test\ntype: short\ndimension: 3\nsizes: 4 3 2\nspacings: 0.5 0.75 2\nendian: {e}\nencoding: {enc}\n"
    write(GOOD, "raw.nrrd", nrrd_head.format(e="little", enc="raw").encode() + b"\n" + i16)
    write(GOOD, "big.nrrd", nrrd_head.format(e="big", enc="raw").encode() + b"\n" + pack("h", VALUES, ">"))
    write(GOOD, "gzip.nrrd", nrrd_head.format(e="little", enc="gzip").encode() + b"\n" + gz(i16))
    write(GOOD, "ascii.nrrd", nrrd_head.format(e="little", enc="ascii") + "\n" + " ".join(map(str, VALUES)) + "\n")
    dirs = "NRRD0005\ntype: int16\ndimension: 3\nsizes: 4 3 2\nspace dimension: 3\n" \
           "space directions: (0.5,0,0) (0,0.75,0) (0,0,2)\nendian: little\nencoding: raw\n"
    write(GOOD, "directions.nrrd", dirs.encode() + b"\n" + i16)
    half = len(i16) // 2
    write(GOOD, "list.nhdr", nrrd_head.format(e="little", enc="raw") + "data file: LIST\nlist_a.raw\nlist_b.raw\n")
    write(GOOD, "list_a.raw", i16[:half])
    write(GOOD, "list_b.raw", i16[half:])
    write(GOOD, "pattern.nhdr", nrrd_head.format(e="little", enc="gzip") + "data file: slice.%02d 1 2 1\n")
    write(GOOD, "slice.01", gz(i16[:half]))
    write(GOOD, "slice.02", gz(i16[half:]))
    write(GOOD, "skip.nhdr", nrrd_head.format(e="little", enc="raw") + "byte skip: -1\ndata file: skip.raw\n")
    write(GOOD, "skip.raw", b"JUNKHEADER" + i16)
    mha = "ObjectType = Image\nNDims = 3\nDimSize = 4 3 2\nElementSpacing = 0.5 0.75 2\nElementType = MET_SHORT\n" \
          "BinaryDataByteOrderMSB = {msb}\nCompressedData = {c}\nElementDataFile = {f}\n"
    write(GOOD, "raw.mha", mha.format(msb="False", c="False", f="LOCAL").encode() + i16)
    write(GOOD, "msb.mha", mha.format(msb="True", c="False", f="LOCAL").encode() + pack("h", VALUES, ">"))
    write(GOOD, "zlib.mha", mha.format(msb="False", c="True", f="LOCAL").encode() + zlib.compress(i16))
    write(GOOD, "detached.mhd", mha.format(msb="False", c="False", f="detached.raw"))
    write(GOOD, "detached.raw", i16)
    # VTI: appended raw with zlib blocks (UInt64 header, as VTK writes engine.vti), inline
    # base64 uncompressed and compressed, appended uncompressed, ascii, big endian
    h, c = vti_blocks(i16, "Q")
    write(GOOD, "appended_zlib.vti", vti('      <DataArray type="Int16" Name="v" format="appended" offset="0"/>', h + c, "UInt64"))
    b64 = base64.b64encode(struct.pack("<I", len(i16))).decode() + base64.b64encode(i16).decode()
    write(GOOD, "base64.vti", vti(f'      <DataArray type="Int16" Name="v" format="binary">\n        {b64}\n      </DataArray>', compressor=False))
    h, c = vti_blocks(i16)
    b64 = base64.b64encode(h).decode() + base64.b64encode(c).decode()
    write(GOOD, "base64_zlib.vti", vti(f'      <DataArray type="Int16" Name="v" format="binary">{b64}</DataArray>'))
    write(GOOD, "appended_raw.vti", vti('      <DataArray type="Int16" Name="v" format="appended" offset="0"/>',
                                         struct.pack("<I", len(i16)) + i16, compressor=False))
    write(GOOD, "ascii.vti", vti('      <DataArray type="Int16" Name="v" format="ascii">' + " ".join(map(str, VALUES)) +
                                 "</DataArray>", compressor=False))
    be = pack("h", VALUES, ">")
    h, c = vti_blocks(be, "I", ">")
    write(GOOD, "big_endian.vti", vti('      <DataArray type="Int16" Name="v" format="appended" offset="0"/>', h + c,
                                      byte_order="BigEndian"))
    # SLC holds u8 only: values mod 256 (all of ours are < 256 except none: max 123)
    write(GOOD, "rle.slc", slc(VALUES))
    write(GOOD, "plain.slc", slc(VALUES, rle=False))
    write(GOOD, "volume.raw", i16)


EXPECTED = {}


def dicom_element(group, elem, vr, value):
    if isinstance(value, str):
        value = value.encode()
        if len(value) % 2:
            value += b"\0" if vr == "UI" else b" "
    head = struct.pack("<HH", group, elem) + vr.encode()
    if vr in ("OB", "OW", "SQ", "UN", "UT"):
        return head + b"\0\0" + struct.pack("<I", len(value)) + value
    return head + struct.pack("<H", len(value)) + value


def dicom_slice(z, values, t=None, jpeg_stream=None, series=2):
    """One explicit-VR little-endian CT slice of the fixture (4 x 3 pixels, i16), written by hand;
    with `t`, of time point t (TemporalPositionIdentifier t + 1) of a 4-D series. With
    `jpeg_stream`, the pixel data is that one JPEG Lossless fragment instead (encapsulated). `series`:
    the last component of its Series Instance UID (another series than the fixture's when not 2)."""
    uid = "1.2.826.0.1.3680043.2.1125.77"
    sop_class = "1.2.840.10008.5.1.4.1.1.2"
    sop = f"{uid}.3.{z + 1}" if t is None else f"{uid}.4.{t + 1}.{z + 1}"
    if series != 2:
        sop = f"{uid}.6.{series}.{z + 1}"
    temporal = b"" if t is None else dicom_element(0x20, 0x100, "IS", str(t + 1))
    meta = (dicom_element(2, 1, "OB", b"\0\1") + dicom_element(2, 2, "UI", sop_class) + dicom_element(2, 3, "UI", sop) +
            dicom_element(2, 0x10, "UI", "1.2.840.10008.1.2.1" if jpeg_stream is None else "1.2.840.10008.1.2.4.70"))
    us = lambda v: struct.pack("<H", v)
    # Instance numbers run against the time points: the temporal position must decide.
    instance = z + 1 if t is None else z + 1 + 10 * (1 - t)
    data = b"".join([
        dicom_element(8, 0x16, "UI", sop_class), dicom_element(8, 0x18, "UI", sop), dicom_element(8, 0x60, "CS", "CT"),
        dicom_element(0x18, 0x50, "DS", "2"), dicom_element(0x20, 0xD, "UI", uid + ".1"), dicom_element(0x20, 0xE, "UI", f"{uid}.{series}"),
        dicom_element(0x20, 0x13, "IS", str(instance)), dicom_element(0x20, 0x32, "DS", f"0\\0\\{2 * z}"),
        dicom_element(0x20, 0x37, "DS", "1\\0\\0\\0\\1\\0"), temporal, dicom_element(0x28, 2, "US", us(1)),
        dicom_element(0x28, 4, "CS", "MONOCHROME2"), dicom_element(0x28, 0x10, "US", us(DIMS[1])),
        dicom_element(0x28, 0x11, "US", us(DIMS[0])), dicom_element(0x28, 0x30, "DS", "0.75\\0.5"),
        dicom_element(0x28, 0x100, "US", us(16)), dicom_element(0x28, 0x101, "US", us(16)), dicom_element(0x28, 0x102, "US", us(15)),
        dicom_element(0x28, 0x103, "US", us(1)),
        dicom_element(0x7FE0, 0x10, "OW", pack("h", values)) if jpeg_stream is None else encapsulated_pixel_data(jpeg_stream)])
    return b"\0" * 128 + b"DICM" + dicom_element(2, 0, "UL", struct.pack("<I", len(meta))) + meta + data


def encapsulated_pixel_data(fragment):
    """(7FE0,0010) of undefined length: an empty offset table, one fragment, the delimiter."""
    item = lambda data: struct.pack("<HHI", 0xFFFE, 0xE000, len(data)) + data
    fragment += b"\0" * (len(fragment) % 2)
    return (struct.pack("<HH", 0x7FE0, 0x10) + b"OB\0\0" + struct.pack("<I", 0xFFFFFFFF) + item(b"") + item(fragment) +
            struct.pack("<HHI", 0xFFFE, 0xE0DD, 0))


def rtdose(planes, offsets, frames_tag=True):
    """An RT dose of the fixture's 4 x 3 pixels, explicit VR little endian: `planes` (lists of the
    dose in units of 0.5 Gy, stored as u32 with Dose Grid Scaling 0.5) at Grid Frame Offset Vector
    `offsets` (mm); Number of Frames only with `frames_tag` (a single-frame dose need not have it)."""
    uid = "1.2.826.0.1.3680043.2.1125.77.8"
    sop_class = "1.2.840.10008.5.1.4.1.1.481.2"
    meta = (dicom_element(2, 1, "OB", b"\0\1") + dicom_element(2, 2, "UI", sop_class) + dicom_element(2, 3, "UI", uid + ".3") +
            dicom_element(2, 0x10, "UI", "1.2.840.10008.1.2.1"))
    us = lambda v: struct.pack("<H", v)
    frames = [dicom_element(0x28, 8, "IS", str(len(planes))), dicom_element(0x28, 9, "AT", struct.pack("<HH", 0x3004, 0xC))] if frames_tag else []
    data = b"".join([
        dicom_element(8, 0x16, "UI", sop_class), dicom_element(8, 0x18, "UI", uid + ".3"), dicom_element(8, 0x60, "CS", "RTDOSE"),
        dicom_element(0x20, 0xD, "UI", uid + ".1"), dicom_element(0x20, 0xE, "UI", uid + ".2"),
        dicom_element(0x20, 0x32, "DS", "0\\0\\0"), dicom_element(0x20, 0x37, "DS", "1\\0\\0\\0\\1\\0"),
        dicom_element(0x28, 2, "US", us(1)), dicom_element(0x28, 4, "CS", "MONOCHROME2")] + frames + [
        dicom_element(0x28, 0x10, "US", us(DIMS[1])), dicom_element(0x28, 0x11, "US", us(DIMS[0])),
        dicom_element(0x28, 0x30, "DS", "0.75\\0.5"), dicom_element(0x28, 0x100, "US", us(32)), dicom_element(0x28, 0x101, "US", us(32)),
        dicom_element(0x28, 0x102, "US", us(31)), dicom_element(0x28, 0x103, "US", us(0)),
        dicom_element(0x3004, 2, "CS", "GY"), dicom_element(0x3004, 4, "CS", "PHYSICAL"), dicom_element(0x3004, 0xA, "CS", "PLAN"),
        dicom_element(0x3004, 0xC, "DS", "\\".join(str(o) for o in offsets)), dicom_element(0x3004, 0xE, "DS", "0.5"),
        dicom_element(0x7FE0, 0x10, "OW", pack("I", [v for plane in planes for v in plane]))])
    return b"\0" * 128 + b"DICM" + dicom_element(2, 0, "UL", struct.pack("<I", len(meta))) + meta + data


def rtdoses():
    """good/rtdose.dcm: the fixture as a 2-frame dose whose offsets decrease (0, -2: the frames run
    against the slice normal, stored last plane first); good/rtdose_1frame.dcm: its first plane as
    a single-frame dose without Number of Frames, whose offset vector still lists two frames."""
    n = DIMS[0] * DIMS[1]
    planes = [[2 * v for v in VALUES[z * n:(z + 1) * n]] for z in range(DIMS[2])]
    write(GOOD, "rtdose.dcm", rtdose(planes[::-1], [0, -2]))
    write(GOOD, "rtdose_1frame.dcm", rtdose(planes[:1], [0, 2], frames_tag=False))


def dicomdir_element(group, elem, vr, value, implicit=False):
    if not implicit:
        return dicom_element(group, elem, vr, value)
    if isinstance(value, str):
        value = value.encode()
        if len(value) % 2:
            value += b"\0" if vr == "UI" else b" "
    return struct.pack("<HHI", group, elem, len(value)) + value


def dicomdir(records, order=None, offsets=True, implicit=False, undefined_items=False):
    """A DICOMDIR (Media Storage Directory) of `records`: (type, [(group, elem, vr, value)...], parent)
    in tree order, parent an index or None. Its items are stored in `order` (a permutation of the
    records; default: tree order) and linked by their offsets from the file's first byte, or all
    offsets 0 (`offsets` False). Explicit VR little endian, or implicit; items of defined length,
    or undefined (`undefined_items`, closed by an item delimitation)."""
    order = order or list(range(len(records)))
    ul = lambda v: struct.pack("<I", v)
    children = {i: [j for j, r in enumerate(records) if r[2] == i] for i in [None] + list(range(len(records)))}
    nxt, lower = {}, {}
    for parent, kids in children.items():
        for a, b in zip(kids, kids[1:]):
            nxt[a] = b
        if parent is not None and kids:
            lower[parent] = kids[0]
    el = lambda g, e, vr, v: dicomdir_element(g, e, vr, v, implicit)

    def item(i, at):
        kind, fields, _ = records[i]
        body = (el(4, 0x1400, "UL", ul(at.get(nxt.get(i), 0))) + el(4, 0x1410, "US", struct.pack("<H", 0xFFFF)) +
                el(4, 0x1420, "UL", ul(at.get(lower.get(i), 0))) + el(4, 0x1430, "CS", kind) +
                b"".join(el(g, e, vr, v) for g, e, vr, v in fields))
        if undefined_items:
            return struct.pack("<HHI", 0xFFFE, 0xE000, 0xFFFFFFFF) + body + struct.pack("<HHI", 0xFFFE, 0xE00D, 0)
        return struct.pack("<HHI", 0xFFFE, 0xE000, len(body)) + body

    ts = "1.2.840.10008.1.2" if implicit else "1.2.840.10008.1.2.1"
    meta = (dicom_element(2, 1, "OB", b"\0\1") + dicom_element(2, 2, "UI", "1.2.840.10008.1.3.10") +
            dicom_element(2, 3, "UI", "1.2.826.0.1.3680043.2.1125.77.9") + dicom_element(2, 0x10, "UI", ts))
    head = b"\0" * 128 + b"DICM" + dicom_element(2, 0, "UL", struct.pack("<I", len(meta))) + meta

    def encode(at):
        roots = children[None]
        ds = (el(4, 0x1130, "CS", "VISTF") + el(4, 0x1200, "UL", ul(at.get(roots[0], 0) if roots else 0)) +
              el(4, 0x1202, "UL", ul(at.get(roots[-1], 0) if roots else 0)) + el(4, 0x1212, "US", struct.pack("<H", 0)))
        items = [item(i, at) for i in order]
        seq = b"".join(items)
        sq_head = struct.pack("<HHI", 4, 0x1220, len(seq)) if implicit else struct.pack("<HH", 4, 0x1220) + b"SQ\0\0" + struct.pack("<I", len(seq))
        start, positions = len(head) + len(ds) + len(sq_head), {}
        for i, it in zip(order, items):
            positions[i] = start
            start += len(it)
        return head + ds + sq_head + seq, positions

    _, positions = encode({})  # offsets are 4 bytes whatever their values: the layout is fixed
    return encode(positions if offsets else {})[0]


def dicomdirs():
    """good/dicomdir: a disc's index of two series, the fixture (1) and the fixture + 1000 (2), whose
    files the DICOMDIR names in upper case (SER1\\IM1) and the disc holds in lower case (ser1/im1);
    good/dicomdir_one: one series, the fixture. dicomdir/: the fuzzer's seeds, the two-series index
    stored otherwise: records out of tree order, no offsets, implicit VR, items of undefined length,
    none at all; and dicomdir/missing."""
    n = DIMS[0] * DIMS[1]
    patient = ("PATIENT", [(0x10, 0x10, "PN", "Fixture^Vistf"), (0x10, 0x20, "LO", "VISTF1")], None)
    study = ("STUDY", [(8, 0x20, "DA", "20240101"), (8, 0x1030, "LO", "fixture study"), (0x20, 0xD, "UI", "1.2.826.0.1.3680043.2.1125.77.1"),
                       (0x20, 0x10, "SH", "1")], 0)

    def series(number, parent):
        return ("SERIES", [(8, 0x60, "CS", "CT"), (0x20, 0xE, "UI", f"1.2.826.0.1.3680043.2.1125.77.{2 if number == 1 else 5}"),
                           (0x20, 0x11, "IS", str(number))], parent)

    def image(folder, z, parent, sop):
        return ("IMAGE", [(4, 0x1500, "CS", f"{folder}\\IM{z + 1}"), (4, 0x1510, "UI", "1.2.840.10008.5.1.4.1.1.2"), (4, 0x1511, "UI", sop),
                          (4, 0x1512, "UI", "1.2.840.10008.1.2.1"), (0x20, 0x13, "IS", str(z + 1))], parent)

    uid = "1.2.826.0.1.3680043.2.1125.77"
    two = [patient, study, series(1, 1), image("SER1", 0, 2, f"{uid}.3.1"), image("SER1", 1, 2, f"{uid}.3.2"), series(2, 1),
           image("SER2", 0, 5, f"{uid}.6.5.1"), image("SER2", 1, 5, f"{uid}.6.5.2")]
    for name, folders, recs in (("dicomdir", ("ser1", "ser2"), two), ("dicomdir_one", ("ser1",), two[:5])):
        root = os.path.join(GOOD, name)
        for k, folder in enumerate(folders):
            os.makedirs(os.path.join(root, folder), exist_ok=True)
            for z in range(DIMS[2]):
                values = [v + 1000 * k for v in VALUES[z * n:(z + 1) * n]]
                write(os.path.join(root, folder), f"im{z + 1}", dicom_slice(z, values, series=2 if k == 0 else 5))
        write(root, "DICOMDIR", dicomdir(recs))
    seeds = os.path.join(HERE, "dicomdir")
    os.makedirs(seeds, exist_ok=True)
    write(seeds, "reordered.dcmdir", dicomdir(two, order=[3, 2, 1, 0, 4, 5, 7, 6]))
    write(seeds, "no_offsets.dcmdir", dicomdir(two, offsets=False))
    write(seeds, "implicit.dcmdir", dicomdir(two, implicit=True))
    write(seeds, "undefined_items.dcmdir", dicomdir(two, undefined_items=True))
    write(seeds, "empty.dcmdir", dicomdir([]))
    dicomdir_missing()


def dicomdir_missing():
    """dicomdir/missing: a disc whose index names a file it does not hold (`info` lists it, with the
    file missing; opening its series is an error)."""
    root = os.path.join(HERE, "dicomdir", "missing")
    os.makedirs(os.path.join(root, "SER1"), exist_ok=True)
    write(os.path.join(root, "SER1"), "IM1", dicom_slice(0, VALUES[:DIMS[0] * DIMS[1]]))
    uid = "1.2.826.0.1.3680043.2.1125.77"
    images = [("IMAGE", [(4, 0x1500, "CS", f"SER1\\IM{z}"), (4, 0x1510, "UI", "1.2.840.10008.5.1.4.1.1.2"), (4, 0x1511, "UI", f"{uid}.3.{z}"),
                         (4, 0x1512, "UI", "1.2.840.10008.1.2.1"), (0x20, 0x13, "IS", str(z))], 2) for z in (1, 2)]
    write(root, "DICOMDIR", dicomdir([("PATIENT", [(0x10, 0x10, "PN", "Fixture^Vistf"), (0x10, 0x20, "LO", "VISTF1")], None),
                                      ("STUDY", [(8, 0x20, "DA", "20240101"), (0x20, 0xD, "UI", f"{uid}.1"), (0x20, 0x10, "SH", "1")], 0),
                                      ("SERIES", [(8, 0x60, "CS", "CT"), (0x20, 0xE, "UI", f"{uid}.2"), (0x20, 0x11, "IS", "1")], 1)] + images))


def npy(values, rows, cols, version=1, dtype="<f4", shape_text=None):
    shape_text = shape_text or f"({rows}, {cols})"
    header = "{'descr': '%s', 'fortran_order': False, 'shape': %s, }" % (dtype, shape_text)
    prefix = 10 if version == 1 else 12
    header += " " * ((64 - (prefix + len(header) + 1) % 64) % 64) + "\n"
    size = struct.pack("<H", len(header)) if version == 1 else struct.pack("<I", len(header))
    return b"\x93NUMPY" + bytes([version, 0]) + size + header.encode() + pack(dtype[-2:].replace("f4", "f").replace("f8", "d"), values)


def maps():
    """2-D maps for `vistf ncut` (and the map fuzzer's seeds): m(x, y) = x + 10 y on 4 x 3."""
    m = [float(x + 10 * y) for y in range(3) for x in range(4)]
    write(GOOD, "map_v1_f4.npy", npy(m, 3, 4))
    write(GOOD, "map_v2_f8.npy", npy(m, 3, 4, version=2, dtype="<f8", shape_text="(3,4)"))
    write(GOOD, "map.csv", "# x + 10 y\n" + "".join(", ".join(str(int(v)) for v in m[4 * y:4 * y + 4]) + "\n" for y in range(3)))
    os.makedirs(os.path.join(GOOD, "dicom_series"), exist_ok=True)
    for z in range(DIMS[2]):
        plane = VALUES[z * DIMS[0] * DIMS[1]:(z + 1) * DIMS[0] * DIMS[1]]
        write(os.path.join(GOOD, "dicom_series"), f"slice{z + 1}.dcm", dicom_slice(z, plane))
    frames4d()


def frames4d():
    """4-D files of two volumes: frame f holds VALUES + 1000 f."""
    frames = [[v + 1000 * f for v in VALUES] for f in range(2)]
    head = "NRRD0004\ntype: short\ndimension: 4\nsizes: {sizes}\nspacings: {sp}\nkinds: {kinds}\nendian: little\nencoding: raw\n\n"
    write(GOOD, "frames_last.nrrd", head.format(sizes="4 3 2 2", sp="0.5 0.75 2 nan", kinds="domain domain domain list").encode() +
          pack("h", frames[0] + frames[1]))
    interleaved = [frames[f][i] for i in range(len(VALUES)) for f in range(2)]
    write(GOOD, "frames_first.nrrd", head.format(sizes="2 4 3 2", sp="nan 0.5 0.75 2", kinds="list domain domain domain").encode() +
          pack("h", interleaved))
    write(GOOD, "frames.mha", "ObjectType = Image\nNDims = 4\nDimSize = 4 3 2 2\nElementSpacing = 0.5 0.75 2 1\n"
          "ElementType = MET_SHORT\nElementDataFile = LOCAL\n".encode() + pack("h", frames[0] + frames[1]))
    folder = os.path.join(GOOD, "dicom_4d")
    os.makedirs(folder, exist_ok=True)
    for t in range(2):
        for z in range(DIMS[2]):
            n = DIMS[0] * DIMS[1]
            write(folder, f"img{(1 - t) * 10 + z + 1:02d}.dcm", dicom_slice(z, frames[t][z * n:(z + 1) * n], t))


def bad(name, data, fragment):
    EXPECTED[name] = fragment
    write(BAD, name, data)


def bads():
    os.makedirs(BAD, exist_ok=True)
    i16 = pack("h", VALUES)
    full = nifti_header() + i16
    bad("nifti_truncated.nii", full[:-10], "truncated")
    bad("nifti_short_header.nii", full[:100], "too short for a NIfTI-1 header")
    bad("nifti_bad_magic.nii", full[:344] + b"xyz\0" + full[348:], "wrong NIfTI magic")
    bad("nifti_bad_header_size.nii", b"\x10\x00\x00\x00" + full[4:], "not a NIfTI file")
    bad("nifti_huge.nii", nifti_header(dims=(32767, 32767, 32767), datatype=64, bitpix=64) + i16, "of memory available")
    bad("nifti_zero_dim.nii", nifti_header(dims=(4, 0, 2)) + i16, "invalid dim[2]")
    bad("nifti_rgb.nii", nifti_header(datatype=128, bitpix=24) + i16, "unsupported NIfTI datatype 128 (rgb24)")
    bad("nrrd_4d_truncated.nrrd", b"NRRD0004\ntype: short\ndimension: 4\nsizes: 4 3 2 2\nendian: little\nencoding: raw\n\n" + i16,
        "truncated")
    bad("nrrd_4d_two_lists.nrrd", b"NRRD0004\ntype: short\ndimension: 4\nsizes: 2 2 3 2\nkinds: list list domain domain\nendian: little\n"
        b"encoding: raw\n\n" + i16, "more than one non-spatial axis")
    bad("nifti_all_nan.nii", nifti_header(datatype=16, bitpix=32) + pack("f", [float("nan")] * len(VALUES)), "every voxel is NaN or infinite")
    z = gz(full)
    corrupt = bytearray(z)
    for i in range(20, 40):
        corrupt[i] ^= 0x5A
    bad("nifti_corrupt.nii.gz", bytes(corrupt), "corrupt compressed data")
    bad("nifti_cut.nii.gz", z[: len(z) // 2], "truncated")
    bad("nifti_vox_offset.nii", nifti_header(vox_offset=100.0) + i16, "lies inside the header")
    head = "NRRD0004\ntype: short\ndimension: 3\nsizes: 4 3 2\nendian: little\nencoding: {enc}\n"
    bad("nrrd_bad_magic.nrrd", b"NRRX0004\n" + head.encode()[9:] + b"\n" + i16, "not a NRRD file")
    bad("nrrd_truncated.nrrd", head.format(enc="raw").encode() + b"\n" + i16[:-5], "truncated")
    bad("nrrd_no_sizes.nrrd", b"NRRD0004\ntype: short\ndimension: 3\nendian: little\nencoding: raw\n\n" + i16, "no \"sizes\" field")
    bad("nrrd_block_type.nrrd", head.format(enc="raw").replace("short", "block").encode() + b"\n" + i16, "unsupported NRRD type")
    bad("nrrd_bzip2.nrrd", head.format(enc="bzip2").encode() + b"\n" + i16, "unsupported NRRD encoding")
    gzd = bytearray(gz(i16))
    for i in range(12, 30):
        gzd[i] ^= 0xFF
    bad("nrrd_corrupt_gzip.nrrd", head.format(enc="gzip").encode() + b"\n" + bytes(gzd), "corrupt compressed data")
    bad("nrrd_overflow.nrrd", head.format(enc="raw").replace("4 3 2", "4000000000 4000000000 4000000000").encode() + b"\n" + i16,
        "of memory available")
    bad("nrrd_missing_file.nhdr", head.format(enc="raw") + "data file: does_not_exist.raw\n", "does_not_exist.raw: cannot open")
    bad("nrrd_bad_line.nrrd", b"NRRD0004\ntype short\n\n", "malformed header line")
    mha = "ObjectType = Image\nNDims = 3\nDimSize = {d}\nElementType = {t}\nCompressedData = {c}\nElementDataFile = LOCAL\n"
    bad("mha_truncated.mha", mha.format(d="4 3 2", t="MET_SHORT", c="False").encode() + i16[:-3], "truncated")
    bad("mha_bad_type.mha", mha.format(d="4 3 2", t="MET_STRING", c="False").encode() + i16, "unsupported ElementType")
    zd = bytearray(zlib.compress(i16))
    for i in range(4, 14):
        zd[i] ^= 0xFF
    bad("mha_corrupt_zlib.mha", mha.format(d="4 3 2", t="MET_SHORT", c="True").encode() + bytes(zd), "corrupt compressed data")
    bad("mha_rgb.mha", (mha.format(d="4 3 2", t="MET_UCHAR", c="False").replace("ElementType", "ElementNumberOfChannels = 3\nElementType")).encode() + bytes(72),
        "channels per voxel")
    bad("mha_negative_dim.mha", mha.format(d="4 -3 2", t="MET_SHORT", c="False").encode() + i16, "invalid dimensions")
    bad("mha_no_datafile.mha", b"ObjectType = Image\nNDims = 3\nDimSize = 4 3 2\n", "no ElementDataFile")
    h, c = vti_blocks(i16, "Q")
    bad("vti_truncated.vti", vti('      <DataArray type="Int16" Name="v" format="appended" offset="0"/>', h + c, "UInt64")[:-60],
        "truncated")
    bad("vti_polydata.vti", b'<?xml version="1.0"?>\n<VTKFile type="PolyData" version="1.0"></VTKFile>\n', "expected ImageData")
    bad("vti_bad_base64.vti", vti('      <DataArray type="Int16" Name="v" format="binary">AAAA!!!!$$$$</DataArray>', compressor=False),
        "invalid base64")
    cc = bytearray(c)
    for i in range(2, len(cc), 7):
        cc[i] ^= 0xFF
    bad("vti_corrupt_zlib.vti", vti('      <DataArray type="Int16" Name="v" format="appended" offset="0"/>', h + bytes(cc), "UInt64"),
        "corrupt compressed data")
    bad("vti_int64.vti", vti('      <DataArray type="Int64" Name="v" format="ascii">1 2 3</DataArray>', compressor=False),
        "unsupported DataArray type")
    bad("vti_no_array.vti", vti("", compressor=False), "no scalar point-data array")
    good_slc = slc(VALUES)
    bad("slc_bad_magic.slc", slc(VALUES, magic="22222"), "not an SLC file")
    bad("slc_truncated.slc", good_slc[:-8], "truncated")
    icon_end = good_slc.index(b"X") + 1 + 12  # header, 'X', a 2 x 2 RGB icon
    bad("slc_rle_overflow.slc", good_slc[:icon_end] + b"20 X" + bytes([0x7f, 1]) * 10, "overflows the slice")
    bad("unknown_format.xyz", b"hello, this is not a volume\n", "unknown volume format")
    bad("unknown_extension.abc", b"\0" * 600, "(known: .nii .nii.gz .hdr/.img .mgz .mgh")
    # A libFuzzer find: Debian's GDCM asserts (aborts) on this; vistf must report it instead.
    os.makedirs(os.path.join(BAD, "dicom_gdcm_abort"), exist_ok=True)
    write(os.path.join(BAD, "dicom_gdcm_abort"), "slice", bytes([2, 0, 1] + [0x7f] * 25 + [0xfc, 0, 0x5b, 0, 0, 0, 0, 0, 0xfc, 0, 0x10, 0]))
    EXPECTED["dicom_gdcm_abort"] = "DICOM"
    # A JPEG Lossless slice whose stream has a marker no JPEG defines: the JPEG library inside
    # GDCM prints its own complaint to stderr and the decode fails, in every build of vistf
    # (the library's code, not ours, decides), so the test of --verbose has text to show.
    os.makedirs(os.path.join(BAD, "dicom_gdcm_prints"), exist_ok=True)
    write(os.path.join(BAD, "dicom_gdcm_prints"), "jpeg_bad_marker.dcm", dicom_slice(0, VALUES[:12], jpeg_stream=b"\xff\xd8\xff\x5a" + b"\x5a" * 52))
    EXPECTED["dicom_gdcm_prints"] = "cannot decode pixel data"
    # A libFuzzer find: the length of (0002,0001) says 4 GiB, and GDCM allocated (and touched)
    # all of it for this 266-byte file; the decoder's memory is now bounded.
    bad("dicom_lying_length.dcm", b"\0" * 128 + bytes.fromhex("4449434d02000000554c040076000000020001004f420000020002ffffff0200020055491a00312e322e3834302e31303030382e352e312e342e312e312e32000200030055492200312e322e3832362e302e312e333638303034332e322e313132352e37372e332e3200020032202000000064006500660067006e00706f0000710088ff83007a007b00"), "DICOM")
    bad("empty.nii", b"", "too short for a NIfTI-1 header")
    bad("analyze_complex.hdr", nifti_header(datatype=32, bitpix=64, magic=b"\0\0\0\0")[:348], "unsupported NIfTI datatype 32")
    n2 = nifti2_header() + i16
    bad("nifti2_truncated.nii", n2[:-10], "truncated")
    bad("nifti2_short_header.nii", n2[:400], "too short for a NIfTI-2 header")
    bad("nifti2_bad_magic.nii", n2[:4] + b"n+2\0\0\0\0\0" + n2[12:], "wrong NIfTI-2 magic")
    bad("nifti2_huge.nii", nifti2_header(dims=(1 << 40, 1 << 40, 4), datatype=64, bitpix=64) + i16, "of memory available")
    bad("nifti2_vox_offset.nii", nifti2_header(vox_offset=100) + i16, "lies inside the header")
    m = mgh("short")
    bad("mgh_truncated.mgh", m[:-7], "truncated")
    bad("mgh_short_header.mgh", m[:200], "too short for an MGH header")
    bad("mgh_version.mgh", b"\0\0\0\2" + m[4:], "not an MGH file")
    bad("mgh_bad_type.mgh", m[:20] + struct.pack(">i", 2) + m[24:], "unsupported MGH type 2")
    bad("mgh_zero_dim.mgh", m[:8] + struct.pack(">i", 0) + m[12:], "invalid dimension 1")
    bad("mgh_huge.mgh", mgh("float", dims=(2000000000, 2000000000, 4))[:284] + i16, "of memory available")
    bad("mgz_cut.mgz", gz(m)[: len(gz(m)) // 2], "MGH header")
    # DICOM whose pixel data ends early (GDCM alone would fill the rest with zeros).
    bad("dicom_truncated_pixels.dcm", dicom_slice(0, VALUES[:12])[:-8], "pixel data is truncated")
    rgb = os.path.join(COLOUR, "rgb.dcm")
    if os.path.exists(rgb):
        bad("dicom_rgb_truncated.dcm", open(rgb, "rb").read()[:-100], "pixel data is truncated")
    with open(os.path.join(BAD, "EXPECTED.txt"), "w") as f:
        f.write("# file<TAB>fragment the error message must contain (written by make_corpus.py)\n")
        for k in sorted(EXPECTED):
            f.write(f"{k}\t{EXPECTED[k]}\n")


def par_header(version="V4.2", dynamics=1, slope=1.0, intercept=0.0):
    """A Philips PAR header for the fixture grid: 4 x 3 pixels, 2 transverse slices, 16 bit."""
    cols = {"V4": 41, "V4.1": 48, "V4.2": 49}[version]
    lines = ["# === DATA DESCRIPTION FILE ======================================================", "#",
             "# Dataset name: vistf fixture", "#", f"# CLINICAL TRYOUT             Research image export tool     {version}", "#",
             "# === GENERAL INFORMATION ========================================================", "#"]
    general = {"Patient name": "fixture", "Max. number of cardiac phases": "1", "Max. number of echoes": "1",
               "Max. number of slices/locations": "2", "Max. number of dynamics": str(dynamics),
               "FOV (ap,fh,rl) [mm]": "2.250  4.000  2.000", "Angulation midslice(ap,fh,rl)[degr]": "0.000  0.000  0.000",
               "Off Centre midslice(ap,fh,rl) [mm]": "0.000  0.000  0.000", "Dynamic scan      <0=no 1=yes> ?": str(int(dynamics > 1)),
               "Repetition time [ms]": "2000.000", "Diffusion         <0=no 1=yes> ?": "0"}
    if version != "V4":
        general.update({"Max. number of diffusion values": "1", "Max. number of gradient orients": "1"})
    if version == "V4.2":
        general["Number of label types   <0=no ASL>"] = "0"
    lines += [f".    {k:<35}:   {v}" for k, v in general.items()]
    lines += ["#", "# === IMAGE INFORMATION ==========================================================", "#  sl ec dyn ...", ""]
    index = 0
    for dyn in range(1, dynamics + 1):
        for sl in (1, 2):
            c = [sl, 1, dyn, 1, 0, 2, index, 16, 100, 4, 3, intercept, slope, 1.0, 100, 200, 0, 0, 0, 0, 0, 0,
                 1.5, 0.5, 0, 1, 0, 2, 0.5, 0.75, 5.0, 0, 0, 0, 1, 90, 0, 0, 0, 0, 0]
            if version != "V4":
                c += [1, 1, 0, 0, 0, 0, 0]
            if version == "V4.2":
                c += [1]
            assert len(c) == cols
            lines.append("  " + " ".join(str(v) for v in c))
            index += 1
    lines += ["", "# === END OF DATA DESCRIPTION FILE ==============================================="]
    return "\n".join(lines) + "\n"


def nc_pad(b):
    return b + b"\0" * ((4 - len(b) % 4) % 4)


def nc_name(s):
    return struct.pack(">I", len(s.encode())) + nc_pad(s.encode())


def nc_attrs(attrs):
    """netCDF attribute list: str values as NC_CHAR, lists as NC_DOUBLE."""
    if not attrs:
        return b"\0" * 8
    out = struct.pack(">II", 0x0C, len(attrs))
    for k, v in attrs.items():
        if isinstance(v, str):
            out += nc_name(k) + struct.pack(">II", 2, len(v)) + nc_pad(v.encode())
        else:
            out += nc_name(k) + struct.pack(">II", 6, len(v)) + pack("d", v, ">")
    return out


def minc1(dims, variables):
    """A netCDF classic (CDF-1) file: dims [(name, length)], variables [(name, dim names,
    attrs, nc_type, data bytes)], laid out as the classic format specification says."""
    ids = {n: i for i, (n, _) in enumerate(dims)}
    head = b"CDF\x01" + struct.pack(">I", 0) + struct.pack(">II", 0x0A, len(dims))
    head += b"".join(nc_name(n) + struct.pack(">I", l) for n, l in dims) + b"\0" * 8
    def var_list(begins):
        out = struct.pack(">II", 0x0B, len(variables))
        for (name, vdims, attrs, nctype, data), begin in zip(variables, begins):
            out += nc_name(name) + struct.pack(">I", len(vdims)) + b"".join(struct.pack(">I", ids[d]) for d in vdims)
            out += nc_attrs(attrs) + struct.pack(">III", nctype, len(nc_pad(data)), begin)
        return out
    size = len(head) + len(var_list([0] * len(variables)))
    begins, at = [], size
    for v in variables:
        begins.append(at)
        at += len(nc_pad(v[4]))
    return head + var_list(begins) + b"".join(nc_pad(v[4]) for v in variables)


MINC_DIM = {"xspace": ("X increases from patient left to right", [1.0, 0, 0]),
            "yspace": ("Y increases from patient posterior to anterior", [0, 1.0, 0]),
            "zspace": ("Z increases from patient inferior to superior", [0, 0, 1.0])}


def parrec_minc():
    """Seeds for PAR/REC and MINC: the fixture volume (MINC: its y step negative, so axis y
    points posterior) and 4-D files whose frame f holds the fixture + 1000 f."""
    i16 = pack("h", VALUES)
    write(GOOD, "parrec.PAR", par_header())
    write(GOOD, "parrec.REC", i16)
    write(GOOD, "parrec_dyn_v4.PAR", par_header("V4", dynamics=2))
    write(GOOD, "parrec_dyn_v4.REC", i16 + pack("h", [v + 1000 for v in VALUES]))
    write(GOOD, "parrec_v41.par", par_header("V4.1", slope=2.0, intercept=-5.0))
    write(GOOD, "parrec_v41.rec", pack("h", [(v + 5) // 2 for v in VALUES]))
    steps = {"xspace": 0.5, "yspace": -0.75, "zspace": 2.0}
    def dim_vars():
        return [(n, [], {"spacing": "regular__", "step": [steps[n]], "start": [0.0], "direction_cosines": MINC_DIM[n][1],
                         "comments": MINC_DIM[n][0]}, 4, b"") for n in ("xspace", "yspace", "zspace")]
    spatial = [("zspace", 2), ("yspace", 3), ("xspace", 4)]
    write(GOOD, "minc1.mnc", minc1(spatial, dim_vars() + [
        ("image-max", [], {}, 6, pack("d", [255.0], ">")), ("image-min", [], {}, 6, pack("d", [0.0], ">")),
        ("image", ["zspace", "yspace", "xspace"], {"signtype": "unsigned", "valid_range": [0.0, 255.0]}, 1, bytes(VALUES))]))
    frames = pack("h", VALUES, ">") + pack("h", [v + 1000 for v in VALUES], ">")
    time = [("time", [], {"spacing": "regular__", "step": [1.0], "start": [0.0]}, 4, b"")]
    write(GOOD, "minc1_frames.mnc", minc1([("time", 2)] + spatial, time + dim_vars() + [
        ("image-max", ["time", "zspace"], {}, 6, pack("d", [32767.0] * 4, ">")),
        ("image-min", ["time", "zspace"], {}, 6, pack("d", [-32768.0] * 4, ">")),
        ("image", ["time", "zspace", "yspace", "xspace"], {"signtype": "signed__"}, 3, frames)]))
    try:
        import h5py
        import numpy as np
    except ImportError:
        print("good/minc2*.mnc: skipped (python3-h5py and python3-numpy are needed)")
        return
    for name, nframes in (("minc2.mnc", 1), ("minc2_frames.mnc", 2)):
        with h5py.File(os.path.join(GOOD, name), "w", track_order=True, libver="earliest") as f:
            root = f.create_group("minc-2.0")
            for n in ("xspace", "yspace", "zspace"):
                d = root.create_dataset("dimensions/" + n, data=np.int32(0))
                d.attrs["spacing"] = np.bytes_("regular__")  # fixed-length strings, as MINC writes them
                d.attrs["step"] = steps[n]
                d.attrs["start"] = 0.0
                d.attrs["direction_cosines"] = np.array(MINC_DIM[n][1])
            vals = np.array(VALUES, dtype=np.uint8 if nframes == 1 else np.int16).reshape(2, 3, 4)
            order = "zspace,yspace,xspace"
            if nframes > 1:
                t = root.create_dataset("dimensions/time", data=np.int32(0))
                t.attrs["spacing"] = np.bytes_("regular__")
                t.attrs["step"] = 1.0
                vals = np.stack([vals, vals + 1000])
                order = "time," + order
            img = root.create_dataset("image/0/image", data=vals, compression="gzip" if nframes > 1 else None)
            img.attrs["dimorder"] = np.bytes_(order)  # fixed-length, as MINC's own tools write
            info = np.iinfo(vals.dtype)
            img.attrs["valid_range"] = np.array([info.min, info.max], dtype=float)
            lo = root.create_dataset("image/0/image-min", data=np.float64(info.min))
            hi = root.create_dataset("image/0/image-max", data=np.float64(info.max))


COLOUR_DIMS = (16, 8)


def nodata():
    os.makedirs(NODATA, exist_ok=True)
    vals = [float(v) for v in VALUES]
    for i in NODATA_NAN:
        vals[i] = float("nan")
    vals[NODATA_INF[0]], vals[NODATA_INF[1]] = float("inf"), float("-inf")
    write(NODATA, "nan_inf.nii", nifti_header(datatype=16, bitpix=32) + pack("f", vals))
    head = "NRRD0004\ntype: double\ndimension: 3\nsizes: 4 3 2\nspacings: 0.5 0.75 2\nendian: big\nencoding: raw\n\n"
    write(NODATA, "nan_inf_be.nrrd", head.encode() + pack("d", vals, ">"))


def colour_pixel(x, y):
    return ((x * 15) % 256, (y * 30) % 256, (x * y * 5) % 256)


def colour():
    if not shutil.which("gdcmimg") or not shutil.which("gdcmconv"):
        print("colour/: skipped (gdcmimg and gdcmconv from libgdcm-tools are needed)")
        return
    os.makedirs(COLOUR, exist_ok=True)
    w, h = COLOUR_DIMS
    px = [colour_pixel(x, y) for y in range(h) for x in range(w)]

    def ybr(r, g, b):  # DICOM PS3.3 C.7.6.3.1.2, full range
        clamp = lambda v: max(0, min(255, int(round(v))))
        return (clamp(0.299 * r + 0.587 * g + 0.114 * b), clamp(-0.168736 * r - 0.331264 * g + 0.5 * b + 128),
                clamp(0.5 * r - 0.418688 * g - 0.081312 * b + 128))

    with tempfile.TemporaryDirectory() as tmp:
        raw = lambda name, data: (open(os.path.join(tmp, name), "wb").write(data), os.path.join(tmp, name))[1]
        interleaved = raw("rgb.raw", bytes(c for p in px for c in p))
        planar = raw("planar.raw", bytes([p[0] for p in px] + [p[1] for p in px] + [p[2] for p in px]))
        ybr_full = raw("ybr.raw", bytes(c for p in px for c in ybr(*p)))
        size = f"{w},{h}"
        run = lambda *a: subprocess.run(a, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        run("gdcmimg", "-i", interleaved, "--size", size, "--spp", "3", "--pi", "RGB", "-o", os.path.join(COLOUR, "rgb.dcm"))
        run("gdcmimg", "-i", planar, "--size", size, "--spp", "3", "--pi", "RGB", "--pc", "1", "-o", os.path.join(COLOUR, "rgb_planar.dcm"))
        run("gdcmimg", "-i", ybr_full, "--size", size, "--spp", "3", "--pi", "YBR_FULL", "-o", os.path.join(COLOUR, "ybr_full.dcm"))
        run("gdcmconv", "--jpeg", os.path.join(COLOUR, "rgb.dcm"), os.path.join(COLOUR, "jpeg_lossless_rgb.dcm"))
        try:
            from PIL import Image
        except ImportError:
            print("colour/jpeg_ybr422.dcm: skipped (python3-pil is needed)")
            return
        im = Image.new("RGB", (w, h))
        for y in range(h):
            for x in range(w):
                im.putpixel((x, y), colour_pixel(x, y))
        jpg = os.path.join(tmp, "c.jpg")
        im.save(jpg, quality=98, subsampling=1)  # 4:2:2, as scanners write YBR_FULL_422
        run("gdcmimg", "-i", jpg, "-o", os.path.join(COLOUR, "jpeg_ybr422.dcm"))


if __name__ == "__main__":
    colour()
    good()
    maps()
    dicomdirs()
    rtdoses()
    parrec_minc()
    bads()
    nodata()
