#!/usr/bin/python3
"""Rewrites the fuzzer's corrupt checkpoints (this folder) for checkpoint format 2.

Format 2 (2026-12-24) stores the root attribute 'format' as a fixed-length string and the loader
refuses a variable-length one before reading it. The corrupt files were found with format 1
(variable-length strings), so without this rewrite they would all stop at that first check and
no longer reach the readers they are regression cases for (array shapes, string datasets). A
scalar variable-length 'format' becomes the fixed-length "sphlub checkpoint 2"; everything else
is left as the fuzzer wrote it (attr_fixed_array.h5 and attr_vlen_array.h5 are about the
attribute's shape and stay; a file HDF5 cannot open stays). Run once per format change:
    /usr/bin/python3 tests/data/bad_checkpoints/upgrade_format.py
"""
import glob
import os

import h5py
import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
for path in sorted(glob.glob(os.path.join(here, "*.h5"))):
    name = os.path.basename(path)
    try:
        f = h5py.File(path, "r+")
    except OSError as e:
        print(f"{name}: left as is ({e})")
        continue
    with f:
        if "format" not in f.attrs:
            print(f"{name}: no format attribute, left as is")
            continue
        tid = f.attrs.get_id("format").get_type()
        scalar = f.attrs.get_id("format").shape == ()
        if tid.get_class() == h5py.h5t.STRING and tid.is_variable_str() and scalar:
            del f.attrs["format"]
            f.attrs.create("format", np.bytes_(b"sphlub checkpoint 2"))
            print(f"{name}: format rewritten fixed-length")
        else:
            print(f"{name}: format left as is (shape {f.attrs.get_id('format').shape})")
