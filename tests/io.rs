//! File-format tests: exact round trips through every writer, files written by
//! the reference implementations (teem's `unu`, VTK 9.1; see
//! tests/data/generate.sh), and real scans shipped by a Debian package.

mod common;
use common::mayavi_file;

use std::path::{Path, PathBuf};

use tessera::grid::{Grid, ScalarType};
use tessera::io::nrrd::{self, NrrdEncoding, NrrdWriteOptions};
use tessera::io::raw::{self, RawLayout};
use tessera::io::{self, vtk, Endian};

const TYPES: [ScalarType; 4] = [
    ScalarType::U8,
    ScalarType::U16,
    ScalarType::I16,
    ScalarType::F32,
];

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("io-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

/// A 3x4x5 grid whose values cover the type's extremes and, for f32, values
/// whose shortest decimal form is long (1/3, π), tiny (subnormal) or huge.
fn test_grid(ty: ScalarType) -> Grid {
    let special: &[f32] = match ty {
        ScalarType::U8 => &[0.0, 255.0, 1.0, 128.0],
        ScalarType::U16 => &[0.0, 65535.0, 256.0, 1.0],
        ScalarType::I16 => &[-32768.0, 32767.0, -1.0, 0.0],
        ScalarType::F32 => &[
            -0.0,
            f32::MAX,
            f32::from_bits(1),
            1.0 / 3.0,
            std::f32::consts::PI,
            -1e-30,
            0.1,
        ],
    };
    let values = (0..60)
        .map(|i| {
            special.get(i).copied().unwrap_or(match ty {
                ScalarType::F32 => (i as f32 * 0.37).sin() * 1e3,
                _ => (i * 3) as f32,
            })
        })
        .collect();
    Grid::with_type(
        [3, 4, 5],
        [0.1, -1.0 / 3.0, 12345.678901234567],
        [1.0 / 3.0, 0.7, 2e-7],
        values,
        ty,
    )
    .unwrap()
}

/// Same geometry, type and bit-identical samples.
fn assert_identical(a: &Grid, b: &Grid, what: &str) {
    assert_eq!(
        (a.dims(), a.origin(), a.spacing()),
        (b.dims(), b.origin(), b.spacing()),
        "{what}"
    );
    assert_eq!(a.scalar_type(), b.scalar_type(), "{what}");
    let bits = |g: &Grid| g.values().iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(a), bits(b), "{what}");
}

#[test]
fn nrrd_round_trips_every_type_encoding_and_layout() {
    let dir = scratch("nrrd-round-trip");
    for ty in TYPES {
        let g = test_grid(ty);
        for encoding in [NrrdEncoding::Raw, NrrdEncoding::Gzip, NrrdEncoding::Ascii] {
            for detached in [false, true] {
                let p = dir.join(format!(
                    "{ty:?}-{encoding:?}-{detached}.{}",
                    if detached { "nhdr" } else { "nrrd" }
                ));
                nrrd::write(&g, &p, &NrrdWriteOptions { encoding, detached }).unwrap();
                let what = format!("{ty:?} {encoding:?} detached={detached}");
                assert_identical(&nrrd::read(&p).unwrap(), &g, &what);
                assert_identical(&io::read_grid(&p).unwrap(), &g, &what);
            }
        }
    }
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("F32-") && !n.ends_with(".nrrd"))
        .collect();
    let mut names = names;
    names.sort();
    assert_eq!(
        names,
        [
            "F32-Ascii-true.nhdr",
            "F32-Ascii-true.txt",
            "F32-Gzip-true.nhdr",
            "F32-Gzip-true.raw.gz",
            "F32-Raw-true.nhdr",
            "F32-Raw-true.raw"
        ]
    );
}

#[test]
fn vtk_round_trips_every_type_ascii_and_binary() {
    let dir = scratch("vtk-round-trip");
    for ty in TYPES {
        let g = test_grid(ty);
        for binary in [false, true] {
            let p = dir.join(format!("{ty:?}-{binary}.vtk"));
            vtk::write(&g, &p, binary).unwrap();
            assert_identical(
                &vtk::read(&p).unwrap(),
                &g,
                &format!("{ty:?} binary={binary}"),
            );
        }
    }
}

#[test]
fn raw_round_trips_every_type_and_byte_order() {
    let dir = scratch("raw-round-trip");
    for ty in TYPES {
        let g = test_grid(ty);
        for endian in [Endian::Little, Endian::Big] {
            let p = dir.join(format!("{ty:?}-{endian:?}.raw"));
            raw::write(&g, &p, endian).unwrap();
            let layout = RawLayout {
                dims: g.dims(),
                origin: g.origin(),
                spacing: g.spacing(),
                scalar_type: ty,
                endian,
                header_bytes: 0,
            };
            assert_identical(
                &raw::read(&p, &layout).unwrap(),
                &g,
                &format!("{ty:?} {endian:?}"),
            );
        }
    }
}

/// v = i + 10 j + 100 k on the 4x3x2 lattice the fixtures hold.
fn lattice(f: impl Fn(f64) -> f32) -> Vec<f32> {
    let mut v = Vec::new();
    for k in 0..2 {
        for j in 0..3 {
            for i in 0..4 {
                v.push(f((i + 10 * j + 100 * k) as f64));
            }
        }
    }
    v
}

#[test]
fn reads_nrrd_written_by_teem() {
    let g = nrrd::read(&data("teem_u16_big.nrrd")).unwrap();
    assert_eq!(
        (g.dims(), g.origin(), g.spacing()),
        ([4, 3, 2], [1.0, 2.0, 3.0], [0.5, 0.25, 2.0])
    );
    assert_eq!(
        (g.scalar_type(), g.values()),
        (ScalarType::U16, &lattice(|v| v as f32)[..])
    );

    let g = nrrd::read(&data("teem_i16_detached.nhdr")).unwrap();
    assert_eq!(
        (g.dims(), g.origin(), g.spacing()),
        ([4, 3, 2], [0.0; 3], [1.5, 2.5, 0.125])
    );
    assert_eq!(
        (g.scalar_type(), g.values()),
        (ScalarType::I16, &lattice(|v| (v - 150.0) as f32)[..])
    );

    let g = nrrd::read(&data("teem_f32_gzip.nrrd")).unwrap();
    assert_eq!((g.dims(), g.spacing()), ([4, 3, 2], [1.0; 3]));
    assert_eq!(
        (g.scalar_type(), g.values()),
        (ScalarType::F32, &lattice(|v| (v / 8.0) as f32)[..])
    );

    let g = nrrd::read(&data("teem_f64_gzip.nhdr")).unwrap();
    assert_eq!(
        (g.scalar_type(), g.values()),
        (ScalarType::F32, &lattice(|v| (v / 10.0) as f32)[..])
    );

    let g = io::read_grid(&data("teem_u8_ascii_2d.nrrd")).unwrap();
    assert_eq!((g.dims(), g.spacing()), ([4, 3, 1], [0.5, 0.75, 1.0]));
    assert_eq!(
        g.values(),
        &[0.0, 1.0, 2.0, 3.0, 250.0, 251.0, 252.0, 253.0, 7.0, 8.0, 9.0, 255.0]
    );
}

#[test]
fn reads_vtk_written_by_vtk() {
    type Case = (&'static str, ScalarType, fn(f64) -> f32);
    let cases: [Case; 5] = [
        ("vtk_u8_ascii.vtk", ScalarType::U8, |v| v as f32),
        ("vtk_i16_binary.vtk", ScalarType::I16, |v| {
            (v - 150.0) as f32
        }),
        ("vtk_u16_binary.vtk", ScalarType::U16, |v| {
            (v * 300.0) as f32
        }),
        ("vtk_f32_binary.vtk", ScalarType::F32, |v| (v * 0.1) as f32),
        ("vtk_f64_ascii.vtk", ScalarType::F32, |v| {
            (v * 0.25 - 3.0) as f32
        }),
    ];
    for (name, ty, f) in cases {
        let g = io::read_grid(&data(name)).unwrap();
        assert_eq!(
            (g.dims(), g.origin(), g.spacing()),
            ([4, 3, 2], [1.0, 2.0, 3.0], [0.5, 0.25, 2.0]),
            "{name}"
        );
        assert_eq!(g.scalar_type(), ty, "{name}");
        assert_eq!(g.values(), &lattice(f)[..], "{name}");
    }
}

#[test]
fn reads_real_ct_heart_from_mayavi2() {
    let Some(p) = mayavi_file("/usr/share/doc/mayavi2/examples/mayavi/data/heart.vtk") else {
        return;
    };
    let g = io::read_grid(&p).unwrap();
    // Figures from VTK 9.1's vtkStructuredPointsReader on the same file.
    assert_eq!(
        (g.dims(), g.origin(), g.spacing()),
        ([32, 32, 12], [0.0; 3], [1.0, 1.0, 4.0])
    );
    assert_eq!(
        (g.scalar_type(), g.range()),
        (ScalarType::F32, [0.0, 255.0])
    );
    assert_eq!(&g.values()[..5], &[16.0, 15.0, 16.0, 18.0, 14.0]);
    assert_eq!(g.value(16, 16, 6), 85.0);
    assert_eq!(g.values().iter().map(|&v| v as f64).sum::<f64>(), 832283.0);
}

#[test]
fn reads_real_ct_foot_slice_from_mayavi2() {
    let Some(p) = mayavi_file("/usr/lib/python3/dist-packages/mayavi/tests/data/foot.raw") else {
        return;
    };
    // Layout from foot.mha beside it: 256x256 MET_UCHAR, spacing 1.
    let layout = RawLayout {
        dims: [256, 256, 1],
        origin: [0.0; 3],
        spacing: [1.0; 3],
        scalar_type: ScalarType::U8,
        endian: Endian::Little,
        header_bytes: 0,
    };
    let g = raw::read(&p, &layout).unwrap();
    assert_eq!(g.range(), [0.0, 218.0]);
    assert_eq!(g.value(128, 128, 0), 93.0);
    assert_eq!(g.values().iter().map(|&v| v as f64).sum::<f64>(), 2055300.0);
}

/// Every prefix of every attached fixture, and every single-byte corruption,
/// gives a grid or an error: readers never panic on malformed input.
#[test]
fn truncated_or_corrupted_files_never_panic() {
    let dir = scratch("corrupt");
    let names = [
        "teem_u16_big.nrrd",
        "teem_f32_gzip.nrrd",
        "teem_u8_ascii_2d.nrrd",
        "vtk_u8_ascii.vtk",
        "vtk_i16_binary.vtk",
        "vtk_f64_ascii.vtk",
    ];
    for name in names {
        let bytes = std::fs::read(data(name)).unwrap();
        let p = dir.join(name);
        for len in 0..bytes.len() {
            std::fs::write(&p, &bytes[..len]).unwrap();
            let _ = io::read_grid(&p);
        }
        for i in 0..bytes.len() {
            for b in [0u8, b'\n', b' ', b'9', 0xff] {
                let mut c = bytes.clone();
                c[i] = b;
                std::fs::write(&p, &c).unwrap();
                let _ = io::read_grid(&p);
            }
        }
    }
}
