#!/usr/bin/python3
"""Where the particles of a CRK run are against the wall and the symmetry planes of
prm/taylor_bar_copper_3d_quarter.prm (wall z = 0, normal +z; symmetry planes x = 0, y = 0).

Without Mechanics/Particle contact the wall and the symmetry planes act through the boundary
faces' points only, so material that was never on those faces, or particles that broke off, are
not held by them (doc/mechanics.md, "Particle contact with the wall and the symmetry planes").
This reads one particles VTU file that ember writes (Output/Formats = vtu; one rank: a run on
several writes a piece a rank, and this reads one) and counts the particles behind the wall and
across the planes, twice: at u(X_I), which the output takes from the uncut basis (near a crack it blends
motion from across it), and at the particles' own coefficients (a free particle's motion).

Usage: particles_behind_wall.py <run>/particles_NNNN.0.vtu
To look at a checkpoint of run.py: ember --resume <checkpoint> --set "Time/End time=<t + 2e-9>"
--set Output/Formats=vtu --set Output/Interval=1 --output-dir <dir>, then this on the last file.
"""
import base64
import re
import struct
import sys
import zlib

import numpy as np

TYPES = {"Float32": "<f4", "Float64": "<f8", "Int32": "<i4", "Int64": "<i8", "UInt8": "<u1"}


def read_arrays(path):
    """The binary (zlib, one block) data arrays of a deal.II VTU file, by name ("Points" for the points)."""
    text = open(path).read()
    arrays = {}
    for match in re.finditer(r'<DataArray type="(\w+)"([^>]*)format="binary">\s*(\S+)\s*</DataArray>', text):
        kind, attributes, data = match.groups()
        name = re.search(r'Name="([^"]*)"', attributes)
        components = re.search(r'NumberOfComponents="(\d+)"', attributes)
        blocks, _, _, _ = struct.unpack("<4I", base64.b64decode(data[:24]))
        if blocks != 1:
            sys.exit(f"{path}: an array in {blocks} compressed blocks; this reader takes one")
        values = np.frombuffer(zlib.decompress(base64.b64decode(data[24:])), dtype=TYPES[kind])
        k = int(components.group(1)) if components else 1
        arrays[name.group(1) if name else "Points"] = values.reshape(-1, k) if k > 1 else values
    return arrays


def count(x, volume, label):
    """Print where the positions @p x stand against the wall and the planes."""
    behind = x[:, 2] < 0
    print(f"{label}: behind the wall (z < 0): {behind.sum()}, {volume[behind].sum() / volume.sum():.4f} of the volume")
    for depth_mm in (0.1, 0.5, 1.0):
        print(f"  more than {depth_mm} mm behind: {(x[:, 2] < -1e-3 * depth_mm).sum()}")
    print(f"  deepest: {-1e3 * np.nanmin(x[:, 2]):.3f} mm")
    for axis, name in ((0, "x"), (1, "y")):
        print(f"  across the {name} = 0 plane by more than 0.1 mm: {(x[:, axis] < -1e-4).sum()} "
              f"(deepest {-1e3 * np.nanmin(x[:, axis]):.3f} mm)")


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    arrays = read_arrays(sys.argv[1])
    volume = arrays["volume"]
    print(f"{len(volume)} particles")
    for label, name in (("at u(X_I)", "displacement_{}"), ("at the coefficients", "displacement_{}_coefficient")):
        x = arrays["Points"] + np.stack([arrays[name.format(c)] for c in "xyz"], axis=1)
        count(x, volume, label)


if __name__ == "__main__":
    main()
