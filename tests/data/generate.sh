#!/bin/sh
# Regenerates the fixtures in this folder with the reference implementations:
# teem's `unu` (Debian package teem-apps 1.12) writes the NRRD files and VTK 9.1's
# vtkStructuredPointsWriter (Debian package python3-vtk9) writes the .vtk files.
# tests/io.rs checks every value, so the fixtures are committed and this script
# is only needed to remake them:
#   apt-get install teem-apps python3-vtk9 && sh tests/data/generate.sh
set -eu
cd "$(dirname "$0")"
unu=teem-unu

# 4x3x2 samples v = i + 10 j + 100 k, as text for `unu make`.
vals=$(/usr/bin/python3 -c 'print(" ".join(str(i + 10*j + 100*k) for k in range(2) for j in range(3) for i in range(4)))')

# unsigned short, big endian, raw, with space directions and origin.
echo "$vals" | $unu make -t ushort -s 4 3 2 -e ascii -spc 3D-right-handed \
    -orig "(1,2,3)" -dirs "(0.5,0,0) (0,0.25,0) (0,0,2)" -k domain domain domain \
  | $unu save -f nrrd -e raw -en big -o teem_u16_big.nrrd

# short (values minus 150), little endian, detached raw, spacings instead of directions.
echo "$vals" | $unu make -t short -s 4 3 2 -e ascii -sp 1.5 2.5 0.125 \
  | $unu 2op - - 150 -t short | $unu save -f nrrd -e raw -en little -o teem_i16_detached.nhdr

# float v/8, gzip attached, with a comment and key/value pairs.
echo "$vals" | $unu make -t float -s 4 3 2 -e ascii -c "teem fixture" -kv "author:=teem" \
  | $unu 2op / - 8 | $unu save -f nrrd -e gzip -o teem_f32_gzip.nrrd

# double v/10 (0.1 steps: not exact in binary, rounded to f32 on reading), detached gzip.
echo "$vals" | $unu make -t double -s 4 3 2 -e ascii -sp 1 1 1 \
  | $unu 2op / - 10 -t double | $unu save -f nrrd -e gzip -en big -o teem_f64_gzip.nhdr

# 2-D unsigned char, ascii.
echo "0 1 2 3 250 251 252 253 7 8 9 255" | $unu make -t uchar -s 4 3 -e ascii -sp 0.5 0.75 \
  | $unu save -f nrrd -e ascii -o teem_u8_ascii_2d.nrrd

# VTK: the same 4x3x2 lattice, origin (1,2,3), spacing (0.5,0.25,2).
/usr/bin/python3 - <<'PY'
from vtkmodules.vtkCommonCore import (vtkDoubleArray, vtkFloatArray, vtkShortArray,
                                      vtkUnsignedCharArray, vtkUnsignedShortArray)
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.vtkIOLegacy import vtkStructuredPointsWriter
v = [i + 10*j + 100*k for k in range(2) for j in range(3) for i in range(4)]
for name, array, f, binary in [
    ("vtk_u8_ascii.vtk", vtkUnsignedCharArray, lambda x: x, False),
    ("vtk_i16_binary.vtk", vtkShortArray, lambda x: x - 150, True),
    ("vtk_u16_binary.vtk", vtkUnsignedShortArray, lambda x: x * 300, True),
    ("vtk_f32_binary.vtk", vtkFloatArray, lambda x: x * 0.1, True),
    ("vtk_f64_ascii.vtk", vtkDoubleArray, lambda x: x * 0.25 - 3, False),
]:
    img = vtkImageData()
    img.SetDimensions(4, 3, 2)
    img.SetOrigin(1, 2, 3)
    img.SetSpacing(0.5, 0.25, 2)
    arr = array()
    arr.SetName("values")
    arr.SetNumberOfTuples(len(v))
    for n, x in enumerate(v):
        arr.SetValue(n, f(x))
    img.GetPointData().SetScalars(arr)
    w = vtkStructuredPointsWriter()
    w.SetInputData(img)
    w.SetFileName(name)
    if binary:
        w.SetFileTypeToBinary()
    w.Write()
PY
