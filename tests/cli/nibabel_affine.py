#!/usr/bin/python3
"""Volumes' placement as nibabel reads it, for tests/cli (Debian's python3-nibabel).

    nibabel_affine.py FILE...
        prints one line per FILE: its 12 numbers, the rows of its 3 x 4 affine (RAS+ mm; the
        last column is the centre of voxel (0, 0, 0)).
    nibabel_affine.py --qform FILE...
        the same of NIfTI files' qforms alone (nibabel's get_qform; all zeros where it is unset).
    nibabel_affine.py --write RAW NX NY NZ OUT A00 A01 A02 A03 A10 ... A23
        writes RAW (float32, little-endian, x fastest) as OUT (.nii, .nii.gz or .mgz, written
        by nibabel) with that affine.

NRRD, which nibabel does not read, is placed from its own header as the NRRD specification
says: "space directions" and "space origin" in a patient space (LPS, LAS or RAS), into RAS+.
"""
import sys

import numpy as np
import nibabel as nib

SIGNS = {'right-anterior-superior': (1, 1, 1), 'ras': (1, 1, 1), 'left-anterior-superior': (-1, 1, 1), 'las': (-1, 1, 1),
         'left-posterior-superior': (-1, -1, 1), 'lps': (-1, -1, 1)}


def vector(text):
    return [float(x) for x in text.strip().strip('()').split(',')]


def nrrd_affine(path):
    fields = {}
    with open(path, 'rb') as f:
        for raw in f:
            line = raw.decode('latin-1').rstrip('\r\n')
            if not line:
                break
            if ': ' in line and not line.startswith('#'):
                key, value = line.split(': ', 1)
                fields[key.strip().lower()] = value.strip()
    signs = np.array(SIGNS[fields['space'].lower()])
    dirs = [vector(v + ')') for v in fields['space directions'].split(')') if v.strip()]
    aff = np.zeros((3, 4))
    for j, d in enumerate(dirs):
        aff[:, j] = np.array(d) * signs
    aff[:, 3] = np.array(vector(fields['space origin'])) * signs
    return aff


def affine(path):
    if path.endswith('.nrrd') or path.endswith('.nhdr'):
        return nrrd_affine(path)
    return nib.load(path).affine[:3]


def write(raw, dims, out, numbers):
    data = np.fromfile(raw, dtype='<f4').reshape(dims[::-1]).transpose(2, 1, 0)
    aff = np.eye(4)
    aff[:3] = np.array(numbers).reshape(3, 4)
    img = nib.MGHImage(data, aff) if out.endswith('.mgz') or out.endswith('.mgh') else nib.Nifti1Image(data, aff)
    img.to_filename(out)


def main(args):
    if args[:1] == ['--write']:
        write(args[1], [int(a) for a in args[2:5]], args[5], [float(a) for a in args[6:18]])
        return
    qform = args[:1] == ['--qform']
    for path in args[1:] if qform else args:
        aff = nib.load(path).header.get_qform()[:3] if qform else affine(path)
        if aff is None:
            aff = np.zeros((3, 4))
        print(path, ' '.join(repr(float(x)) for x in np.asarray(aff).ravel()))


main(sys.argv[1:])
