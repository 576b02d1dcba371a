//! Property tests of every file reader (issue 22, item 8): valid files that
//! Tessera's own writers produce are mutated — truncated, bit-flipped,
//! numbers replaced by huge, negative, non-finite or out-of-range ones,
//! 32-bit words overwritten (counts, floats), bytes inserted or deleted
//! (wrong byte counts) — and read back. Every read must return `Ok` or an
//! `Err` whose message starts with the path of one of the files read (or,
//! for an I/O error, of the file a mutated header names); an error about a
//! text file must name its line, unless the fault belongs to no line
//! ([`NOT_OF_A_LINE`]); and no read may panic, abort or allocate beyond a
//! stated bound.
//!
//! The bound. A counting global allocator records the peak of live heap
//! bytes during each read (one test runs at a time, see [`SERIAL`]). A read
//! may hold the file, the values it decodes and the mesh it builds, each a
//! small multiple of the file (the largest is text OBJ, where an 8-byte face
//! record `f 1 2 3` becomes a corner list, offsets and indices, ~60 bytes,
//! with vectors growing by doubling), plus buffers of fixed size (an 8 KiB
//! `BufReader`, a gzip decoder's window and tables, ~50 KiB). The stated
//! bound is [`BYTES_PER_FILE_BYTE`] × the bytes of the files read plus
//! [`SLACK`]; the valid files here peak at 8–62 KiB for 36–2,509 bytes. A
//! count in a header that drove an allocation exceeds it: reserving the
//! triangle count of a mutated binary STL header, capped at 256 MiB, fails
//! this test at once (checked when the test was written).
//!
//! Fixed seeds (one per format, from its name) make every run the same;
//! [`CASES`] cases per format, ~1 s per format in a debug build.

use std::alloc::{GlobalAlloc, Layout, System};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};
use std::sync::{Mutex, MutexGuard, OnceLock};
use tessera::attributes::NamedArray;

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestCaseError, TestRunner};

use tessera::contour::PolygonStack;
use tessera::grid::marschner_lobb;
use tessera::hex::hex_block;
use tessera::io::{self, nrrd, surface};
use tessera::io::{read_creases, read_shape, write_shape};
use tessera::subdiv::SubdivShape;
use tessera::surface::shapes::cube;
use tessera::surface::SurfaceMesh;
use tessera::tet::{tetrahedralize_grid, CellSplit};

/// Cases per format.
const CASES: u32 = 256;
/// Peak live heap bytes allowed per byte of the files a read takes.
const BYTES_PER_FILE_BYTE: usize = 32;
/// Peak live heap bytes allowed on top: buffers of fixed size (a 64 KiB
/// `BufReader`, a gzip decoder's 32 KiB window and tables, hash maps'
/// first allocations) and the path strings of messages.
const SLACK: usize = 128 << 10;

/// The system allocator, counting live bytes and their peak.
struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

fn grew(bytes: usize) {
    let now = LIVE.fetch_add(bytes, Relaxed) + bytes;
    PEAK.fetch_max(now, Relaxed);
}

// SAFETY: every call is passed to `System` unchanged; the counters only
// observe sizes.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = System.alloc(layout);
        if !p.is_null() {
            grew(layout.size());
        }
        p
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        let p = System.alloc_zeroed(layout);
        if !p.is_null() {
            grew(layout.size());
        }
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout);
        LIVE.fetch_sub(layout.size(), Relaxed);
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let p = System.realloc(ptr, layout, new_size);
        if !p.is_null() {
            // The old block may still be live while the new one is filled:
            // count both, then release the old.
            grew(new_size);
            LIVE.fetch_sub(layout.size(), Relaxed);
        }
        p
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Held by each test for its whole run, setting up its files included, so
/// that only one read is measured at a time and no other test's
/// allocations count in its peak.
static SERIAL: Mutex<()> = Mutex::new(());

/// Waits for the other tests to finish; the guard lets them go on.
fn serial() -> MutexGuard<'static, ()> {
    SERIAL.lock().unwrap_or_else(|e| e.into_inner())
}

/// The peak of live heap bytes above those live at the start while `f` runs.
fn peak_of<T>(f: impl FnOnce() -> T) -> (T, usize) {
    let base = LIVE.load(Relaxed);
    PEAK.store(base, Relaxed);
    let out = f();
    (out, PEAK.load(Relaxed).saturating_sub(base))
}

/// One file format: valid files to mutate and the reader to run on them.
struct Format {
    name: &'static str,
    /// The files, by name, in a directory of their own; the reader is given
    /// the first.
    files: Vec<(String, Vec<u8>)>,
    /// Which files the mutations touch (indices into `files`).
    mutable: Vec<usize>,
    read: fn(&Path) -> tessera::Result<()>,
}

/// What one mutation does to the bytes of a file.
#[derive(Debug, Clone)]
enum Mutation {
    Truncate(prop::sample::Index),
    FlipBit(prop::sample::Index, u8),
    /// Replace the number-like token at an index with `NUMBERS[k]`.
    Number(prop::sample::Index, prop::sample::Index),
    /// Overwrite 4 bytes (little or big endian) with `WORDS[k]`.
    Word(prop::sample::Index, prop::sample::Index, bool),
    Insert(prop::sample::Index, Vec<u8>),
    Delete(prop::sample::Index, usize),
}

/// Replacement numbers: huge, negative, past 32 and 64 bits, non-finite,
/// extreme exponents, fractional where integers belong, empty.
const NUMBERS: [&str; 16] = [
    "0",
    "-1",
    "-2147483649",
    "2147483647",
    "4294967295",
    "4294967296",
    "18446744073709551616",
    "99999999999999999999999999",
    "nan",
    "NaN",
    "inf",
    "-inf",
    "1e308",
    "4.9e-324",
    "2.5",
    "",
];

/// Replacement 32-bit words: counts at the limits, f32 NaN and infinity.
const WORDS: [u32; 7] = [
    0,
    1,
    0x7fff_ffff,
    0x8000_0000,
    0xffff_ffff,
    0x7fc0_0000,
    0x7f80_0000,
];

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        any::<prop::sample::Index>().prop_map(Mutation::Truncate),
        (any::<prop::sample::Index>(), 0u8..8).prop_map(|(i, b)| Mutation::FlipBit(i, b)),
        (any::<prop::sample::Index>(), any::<prop::sample::Index>())
            .prop_map(|(i, k)| Mutation::Number(i, k)),
        (
            any::<prop::sample::Index>(),
            any::<prop::sample::Index>(),
            any::<bool>()
        )
            .prop_map(|(i, k, big)| Mutation::Word(i, k, big)),
        (
            any::<prop::sample::Index>(),
            prop::collection::vec(any::<u8>(), 1..8)
        )
            .prop_map(|(i, b)| Mutation::Insert(i, b)),
        (any::<prop::sample::Index>(), 1usize..16).prop_map(|(i, n)| Mutation::Delete(i, n)),
    ]
}

/// The spans of number-like tokens (digits, signs, points, exponents and
/// the letters of nan/inf) of `bytes`.
fn number_spans(bytes: &[u8]) -> Vec<(usize, usize)> {
    let numeric = |b: u8| b.is_ascii_digit() || b"+-.eEnaifNAI".contains(&b);
    let mut spans = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i].is_ascii_digit() {
            let mut start = i;
            while start > 0 && numeric(bytes[start - 1]) {
                start -= 1;
            }
            let mut end = i;
            while end < bytes.len() && numeric(bytes[end]) {
                end += 1;
            }
            spans.push((start, end));
            i = end;
        } else {
            i += 1;
        }
    }
    spans
}

fn apply(bytes: &mut Vec<u8>, m: &Mutation) {
    let len = bytes.len().max(1);
    match m {
        Mutation::Truncate(i) => bytes.truncate(i.index(len)),
        Mutation::FlipBit(i, b) => {
            if !bytes.is_empty() {
                let i = i.index(bytes.len());
                bytes[i] ^= 1 << b;
            }
        }
        Mutation::Number(i, k) => {
            let spans = number_spans(bytes);
            if !spans.is_empty() {
                let (start, end) = spans[i.index(spans.len())];
                let with = NUMBERS[k.index(NUMBERS.len())].as_bytes();
                bytes.splice(start..end, with.iter().copied());
            }
        }
        Mutation::Word(i, k, big) => {
            if bytes.len() >= 4 {
                let at = i.index(bytes.len() - 3);
                let w = WORDS[k.index(WORDS.len())];
                let b = if *big {
                    w.to_be_bytes()
                } else {
                    w.to_le_bytes()
                };
                bytes[at..at + 4].copy_from_slice(&b);
            }
        }
        Mutation::Insert(i, b) => {
            let at = i.index(bytes.len() + 1);
            bytes.splice(at..at, b.iter().copied());
        }
        Mutation::Delete(i, n) => {
            if !bytes.is_empty() {
                let at = i.index(bytes.len());
                let end = (at + n).min(bytes.len());
                bytes.drain(at..end);
            }
        }
    }
}

/// A scratch directory for one format.
fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("parsers-prop-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs the mutation property on `format` with a fixed seed.
fn check(format: Format) {
    let dir = scratch(format.name);
    let paths: Vec<PathBuf> = format.files.iter().map(|(n, _)| dir.join(n)).collect();
    for (path, (_, bytes)) in paths.iter().zip(&format.files) {
        std::fs::write(path, bytes).unwrap();
    }
    // The valid files read back, within the bound.
    let total: usize = format.files.iter().map(|(_, b)| b.len()).sum();
    let (valid, peak) = peak_of(|| (format.read)(&paths[0]));
    assert!(
        valid.is_ok(),
        "{}: valid files fail: {valid:?}",
        format.name
    );
    let bound = BYTES_PER_FILE_BYTE * total + SLACK;
    assert!(
        peak <= bound,
        "{}: valid files peak {peak} > {bound}",
        format.name
    );
    eprintln!(
        "{}: {total} bytes of valid files, peak {peak} bytes while reading",
        format.name
    );

    let seed = format.name.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ b as u64).wrapping_mul(0x100_0000_01b3)
    });
    let config = Config {
        cases: CASES,
        rng_seed: RngSeed::Fixed(seed),
        failure_persistence: None,
        max_shrink_iters: 256,
        ..Config::default()
    };
    let strategy = (
        any::<prop::sample::Index>(),
        prop::collection::vec(mutation(), 1..4),
    );
    let mut runner = TestRunner::new(config);
    let result = runner.run(&strategy, |(which, mutations)| {
        let k = format.mutable[which.index(format.mutable.len())];
        let mut bytes = format.files[k].1.clone();
        for m in &mutations {
            apply(&mut bytes, m);
        }
        std::fs::write(&paths[k], &bytes).unwrap();
        let total = total - format.files[k].1.len() + bytes.len();
        let (outcome, peak) =
            peak_of(|| catch_unwind(AssertUnwindSafe(|| (format.read)(&paths[0]))));
        std::fs::write(&paths[k], &format.files[k].1).unwrap();
        let outcome = outcome
            .map_err(|_| TestCaseError::fail(format!("the reader panicked on {mutations:?}")))?;
        let bound = BYTES_PER_FILE_BYTE * total + SLACK;
        prop_assert!(
            peak <= bound,
            "peak {peak} bytes > bound {bound} for {total} bytes of files"
        );
        if let Err(e) = outcome {
            // One of the files, or (a mutated `data file` field) the file
            // the header names, which the I/O error reports.
            let names_a_file = paths
                .iter()
                .any(|p| e.message.starts_with(&format!("{}: ", p.display())))
                || (e.kind == tessera::ErrorKind::Io
                    && e.message.starts_with(&format!("{}/", dir.display())));
            prop_assert!(names_a_file, "the message names no file: {}", e.message);
            // A message about the mutated file, when that is text.
            let text = std::str::from_utf8(&format.files[k].1).is_ok()
                && e.message.starts_with(&format!("{}: ", paths[k].display()));
            prop_assert!(
                !text || names_a_line(&e.message),
                "the message about a text file names no line: {}",
                e.message
            );
        }
        Ok(())
    });
    if let Err(e) = result {
        panic!("{}: {e}", format.name);
    }
}

/// Faults of a text file that belong to no line, named in their messages:
/// a required header field that is absent, data that is absent, a file no
/// longer starting with `solid` read as binary STL, and an element of the
/// mesh (by index) that fails validation after reading.
const NOT_OF_A_LINE: [&str; 6] = [
    "missing required field",
    "no data:",
    "binary STL",
    "has a non-finite value",
    "is degenerate",
    "is inverted",
];

/// Whether an error about a text file names its line, or is one of the
/// faults in [`NOT_OF_A_LINE`].
fn names_a_line(message: &str) -> bool {
    message.contains(": line ") || NOT_OF_A_LINE.iter().any(|m| message.contains(m))
}

fn bytes_of(dir: &Path, name: &str, write: impl FnOnce(&Path)) -> (String, Vec<u8>) {
    let p = dir.join(name);
    write(&p);
    (name.to_owned(), std::fs::read(&p).unwrap())
}

/// A cube with per-vertex normals and one attribute, for the formats that
/// carry them.
fn decorated_cube() -> SurfaceMesh {
    let m = cube();
    let normals = m
        .positions()
        .iter()
        .map(|p| {
            let d = p.map(|c| c - 0.5);
            let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            d.map(|c| c / l)
        })
        .collect();
    let mut m = m.with_normals(normals).unwrap();
    let values = (0..m.positions().len()).map(|i| i as f64 * 0.5).collect();
    m.add_attribute(NamedArray {
        name: "w".into(),
        values,
    })
    .unwrap();
    m
}

/// Files written once for all formats (in a directory of their own).
fn written() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| scratch("sources"))
}

fn grid_format(name: &'static str, file: &str, write: impl FnOnce(&Path)) -> Format {
    let files = vec![bytes_of(written(), file, write)];
    Format {
        name,
        files,
        mutable: vec![0],
        read: |p| io::read_grid(p).map(drop),
    }
}

fn nrrd_options(encoding: nrrd::NrrdEncoding, detached: bool) -> nrrd::NrrdWriteOptions {
    nrrd::NrrdWriteOptions { encoding, detached }
}

#[test]
fn nrrd_attached_raw() {
    let _serial = serial();
    let g = marschner_lobb(6).unwrap();
    let o = nrrd_options(nrrd::NrrdEncoding::Raw, false);
    check(grid_format("nrrd-raw", "a.nrrd", |p| {
        nrrd::write(&g, p, &o).unwrap()
    }));
}

#[test]
fn nrrd_attached_gzip() {
    let _serial = serial();
    let g = marschner_lobb(6).unwrap();
    let o = nrrd_options(nrrd::NrrdEncoding::Gzip, false);
    check(grid_format("nrrd-gzip", "g.nrrd", |p| {
        nrrd::write(&g, p, &o).unwrap()
    }));
}

#[test]
fn nrrd_attached_ascii() {
    let _serial = serial();
    let g = marschner_lobb(5).unwrap();
    let o = nrrd_options(nrrd::NrrdEncoding::Ascii, false);
    check(grid_format("nrrd-ascii", "t.nrrd", |p| {
        nrrd::write(&g, p, &o).unwrap()
    }));
}

/// A detached header and its data file (raw or gzip), both mutated.
fn nrrd_detached(name: &'static str, encoding: nrrd::NrrdEncoding) -> Format {
    let g = marschner_lobb(6).unwrap();
    let dir = scratch(&format!("{name}-source"));
    let header = dir.join("d.nhdr");
    nrrd::write(&g, &header, &nrrd_options(encoding, true)).unwrap();
    let mut files = vec![("d.nhdr".to_owned(), std::fs::read(&header).unwrap())];
    for entry in std::fs::read_dir(&dir).unwrap() {
        let p = entry.unwrap().path();
        let n = p.file_name().unwrap().to_string_lossy().into_owned();
        if n != "d.nhdr" {
            files.push((n, std::fs::read(&p).unwrap()));
        }
    }
    assert_eq!(files.len(), 2, "a header and one data file");
    Format {
        name,
        files,
        mutable: vec![0, 1],
        read: |p| io::read_grid(p).map(drop),
    }
}

#[test]
fn nrrd_detached_raw() {
    let _serial = serial();
    check(nrrd_detached("nhdr-raw", nrrd::NrrdEncoding::Raw));
}

#[test]
fn nrrd_detached_gzip() {
    let _serial = serial();
    check(nrrd_detached("nhdr-gzip", nrrd::NrrdEncoding::Gzip));
}

#[test]
fn vtk_structured_points_binary_and_ascii() {
    let _serial = serial();
    let g = marschner_lobb(6).unwrap();
    check(grid_format("vtk-points-binary", "b.vtk", |p| {
        io::vtk::write(&g, p, true).unwrap()
    }));
    check(grid_format("vtk-points-ascii", "a.vtk", |p| {
        io::vtk::write(&g, p, false).unwrap()
    }));
}

fn surface_format(name: &'static str, file: &str, write: impl FnOnce(&Path)) -> Format {
    Format {
        name,
        files: vec![bytes_of(written(), file, write)],
        mutable: vec![0],
        read: |p| io::read_surface(p).map(drop),
    }
}

#[test]
fn obj_off_and_vtk_polydata() {
    let _serial = serial();
    let m = decorated_cube();
    check(surface_format("obj", "m.obj", |p| {
        surface::obj::write_obj(&m, p).unwrap()
    }));
    check(surface_format("off", "m.off", |p| {
        surface::off::write_off(&m, p).unwrap()
    }));
    check(surface_format("vtk-polydata", "m.vtk", |p| {
        surface::polydata::write_polydata(&m, p).unwrap()
    }));
}

#[test]
fn ply_ascii_and_binary() {
    let _serial = serial();
    let m = decorated_cube();
    check(surface_format("ply-ascii", "a.ply", |p| {
        surface::ply::write_ply(&m, p, false).unwrap()
    }));
    check(surface_format("ply-binary", "b.ply", |p| {
        surface::ply::write_ply(&m, p, true).unwrap()
    }));
}

#[test]
fn stl_binary_and_ascii() {
    let _serial = serial();
    let m = cube();
    check(surface_format("stl-binary", "b.stl", |p| {
        surface::stl::write_stl(&m, p).unwrap()
    }));
    let text = {
        let mut t = String::from("solid cube\n");
        for f in m.faces() {
            for k in 1..f.len() - 1 {
                t += "facet normal 0 0 0\nouter loop\n";
                for v in [f[0], f[k], f[k + 1]] {
                    let p = m.positions()[v as usize];
                    t += &format!("vertex {} {} {}\n", p[0], p[1], p[2]);
                }
                t += "endloop\nendfacet\n";
            }
        }
        t + "endsolid cube\n"
    };
    check(surface_format("stl-ascii", "a.stl", |p| {
        std::fs::write(p, &text).unwrap()
    }));
}

/// A small tet mesh with a point attribute.
fn tets() -> tessera::tet::TetData {
    tetrahedralize_grid(&marschner_lobb(3).unwrap(), CellSplit::Five).unwrap()
}

#[test]
fn tetgen_node_ele_face() {
    let _serial = serial();
    let mut data = tets();
    data.faces = vec![[0, 1, 2], [1, 2, 3]];
    data.face_markers = Some(vec![1, 2]);
    data.point_markers = Some(vec![0; data.points.len()]);
    let dir = scratch("tetgen-source");
    io::tetgen::write_tetgen(&dir.join("m"), &data, true).unwrap();
    let files = ["m.ele", "m.node", "m.face"]
        .map(|n| (n.to_owned(), std::fs::read(dir.join(n)).unwrap()))
        .to_vec();
    check(Format {
        name: "tetgen",
        files,
        mutable: vec![0, 1, 2],
        read: |p| io::read_tetmesh(p).map(drop),
    });
}

#[test]
fn vtk_unstructured_grids_of_tets_and_hexes() {
    let _serial = serial();
    let data = tets();
    for (name, binary) in [("vtk-ugrid-ascii", false), ("vtk-ugrid-binary", true)] {
        let file = format!("{name}.vtk");
        let files = vec![bytes_of(written(), &file, |p| {
            io::vtk::ugrid::write_ugrid(p, &data, binary).unwrap()
        })];
        check(Format {
            name,
            files,
            mutable: vec![0],
            read: |p| io::read_tetmesh(p).map(drop),
        });
    }
    let hexes = hex_block([2, 2, 1], [1.0; 3]).unwrap();
    let files = vec![bytes_of(written(), "hex.vtk", |p| {
        io::write_hex_vtk(&hexes, p).unwrap()
    })];
    check(Format {
        name: "hex-vtk",
        files,
        mutable: vec![0],
        read: |p| io::read_hex_vtk(p).map(drop),
    });
}

#[test]
fn hex_tags_and_crease_files() {
    let _serial = serial();
    let files = vec![(
        "t.tags".to_owned(),
        b"# tags\ncorner 0\nedge 0 1\nface 0 1 4 3\n".to_vec(),
    )];
    check(Format {
        name: "hex-tags",
        files,
        mutable: vec![0],
        read: |p| io::read_hex_tags(p).map(drop),
    });
    let files = vec![(
        "c.txt".to_owned(),
        b"# creases of the cube\ncrease 0 1 2.5\ncorner 3 10\nhole 5\n".to_vec(),
    )];
    check(Format {
        name: "creases",
        files,
        mutable: vec![0],
        read: |p| read_creases(p, &cube()).map(drop),
    });
}

#[test]
fn subdivision_shapes_with_tags() {
    let _serial = serial();
    let mut shape = SubdivShape::new(cube());
    shape.tags.creases.push(([0, 1], 2.0));
    shape.tags.corners.push((3, 10.0));
    let files = vec![bytes_of(written(), "s.obj", |p| {
        write_shape(&shape, p).unwrap()
    })];
    check(Format {
        name: "shape-obj",
        files,
        mutable: vec![0],
        read: |p| read_shape(p).map(drop),
    });
}

#[test]
fn point_clouds() {
    let _serial = serial();
    let text = b"# x y z\n0 0 0\n1 0 0 0.5\n0 1 0\n0 0 1\n".to_vec();
    for (name, file) in [("points-xyz", "p.xyz"), ("points-pts", "p.pts")] {
        let mut bytes = text.clone();
        if file.ends_with(".pts") {
            bytes.splice(0..0, b"4\n".iter().copied());
        }
        check(Format {
            name,
            files: vec![(file.to_owned(), bytes)],
            mutable: vec![0],
            read: |p| io::read_points(p).map(drop),
        });
    }
    let m = decorated_cube();
    for (name, file) in [("points-obj", "p.obj"), ("points-ply", "p.ply")] {
        let files = vec![bytes_of(written(), file, |p| {
            io::write_surface(&m, p).unwrap()
        })];
        check(Format {
            name,
            files,
            mutable: vec![0],
            read: |p| io::read_points(p).map(drop),
        });
    }
    let dir = scratch("points-node-source");
    io::tetgen::write_tetgen(&dir.join("n"), &tets(), false).unwrap();
    check(Format {
        name: "points-node",
        files: vec![(
            "n.node".to_owned(),
            std::fs::read(dir.join("n.node")).unwrap(),
        )],
        mutable: vec![0],
        read: |p| io::read_points(p).map(drop),
    });
}

#[test]
fn polygon_stacks() {
    let _serial = serial();
    let stack = PolygonStack::from_grid(&marschner_lobb(8).unwrap(), 2, 0.5).unwrap();
    let files = vec![bytes_of(written(), "s.stack", |p| {
        io::polygon_stack::write(p, &stack).unwrap()
    })];
    check(Format {
        name: "polygon-stack",
        files,
        mutable: vec![0],
        read: |p| io::polygon_stack::read(p).map(drop),
    });
}

#[test]
fn raw_samples_with_a_layout() {
    let _serial = serial();
    let g = marschner_lobb(4).unwrap();
    let files = vec![bytes_of(written(), "r.raw", |p| {
        io::raw::write(&g, p, io::Endian::Little).unwrap()
    })];
    check(Format {
        name: "raw",
        files,
        mutable: vec![0],
        read: |p| {
            let layout = io::raw::RawLayout {
                dims: [4, 4, 4],
                origin: [0.0; 3],
                spacing: [1.0; 3],
                scalar_type: tessera::grid::ScalarType::F32,
                endian: io::Endian::Little,
                header_bytes: 0,
            };
            io::raw::read(p, &layout).map(drop)
        },
    });
}
