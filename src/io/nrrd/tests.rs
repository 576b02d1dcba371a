//! NRRD reader and writer tests on hand-written headers.

use std::path::{Path, PathBuf};

use super::*;
use crate::error::expect_error;
use crate::grid::ScalarType;
use crate::io::testutil::{assert_parse_case, scratch};
use crate::ErrorKind;

/// Writes `header` followed by `data` as `dir/name`.
fn file(dir: &Path, name: &str, header: &str, data: &[u8]) -> PathBuf {
    let p = dir.join(name);
    let mut bytes = header.as_bytes().to_vec();
    bytes.extend_from_slice(data);
    std::fs::write(&p, bytes).unwrap();
    p
}

/// Asserts that reading `p` fails as parse-error case `i`, naming `p` and
/// containing `expected`.
fn assert_read_fails(i: usize, p: &Path, expected: &str) {
    assert_parse_case(i, &read(p).unwrap_err(), &p.display().to_string(), expected);
}

/// The message of the parse error reading `p` gives.
fn parse_error(p: &Path) -> String {
    let e = read(p).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Parse, "{}", e.message);
    assert!(
        e.message.starts_with(&p.display().to_string()),
        "{}",
        e.message
    );
    e.message
}

const U8_2X2: &str = "NRRD0004\ntype: uchar\ndimension: 2\nsizes: 2 2\nencoding: raw\n";

#[test]
fn reads_spacings_2d_comments_and_key_values() {
    let dir = scratch("nrrd-spacings");
    let h =
        "NRRD0001\n# a comment\ntype: unsigned char\ndimension: 2\nsizes: 3 2\nspacings: 0.5 NaN\n\
             axis mins: 1 2\nanswer:=42: forty-two\ncontent: x: y\nencoding: raw\n\n";
    let g = read(&file(&dir, "a.nrrd", h, &[1, 2, 3, 4, 5, 6])).unwrap();
    assert_eq!(g.dims(), [3, 2, 1]);
    assert_eq!(g.spacing(), [0.5, 1.0, 1.0]);
    assert_eq!(g.origin(), [1.0, 2.0, 0.0]);
    assert_eq!(g.values(), &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
    assert_eq!(g.scalar_type(), ScalarType::U8);
}

#[test]
fn reads_big_endian_with_line_and_byte_skip() {
    let dir = scratch("nrrd-skip");
    let h = "NRRD0005\ntype: int16_t\ndimension: 1\nsizes: 3\nendian: big\nencoding: raw\nline skip: 2\nbyte skip: 3\n\n";
    let mut data = b"first line\nsecond\nXYZ".to_vec();
    for v in [-2i16, 300, 7] {
        data.extend_from_slice(&v.to_be_bytes());
    }
    let g = read(&file(&dir, "s.nrrd", h, &data)).unwrap();
    assert_eq!(g.values(), &[-2.0, 300.0, 7.0]);
    assert_eq!(g.dims(), [3, 1, 1]);
    let h = "NRRD0005\ntype: ushort\ndimension: 1\nsizes: 2\nendian: little\nencoding: raw\nbyte skip: -1\n\n";
    let g = read(&file(&dir, "e.nrrd", h, &[9, 9, 9, 1, 0, 0, 1])).unwrap();
    assert_eq!(g.values(), &[1.0, 256.0]);
}

#[test]
fn reads_space_directions_with_flips_and_none() {
    let dir = scratch("nrrd-directions");
    let h = "NRRD0004\ntype: float\ndimension: 3\nspace: left-posterior-superior\nsizes: 2 1 1\n\
             space directions: (-0.5, 0, 0) none (0,0,3)\nspacings: nan 2 nan\nendian: little\n\
             encoding: raw\nspace origin: (10,20,30)\n\n";
    let data: Vec<u8> = [1.5f32, 2.5].iter().flat_map(|v| v.to_le_bytes()).collect();
    let g = read(&file(&dir, "d.nrrd", h, &data)).unwrap();
    assert_eq!(g.origin(), [9.5, 20.0, 30.0]);
    assert_eq!(g.spacing(), [0.5, 2.0, 3.0]);
    assert_eq!(g.values(), &[2.5, 1.5]);
    let h = "NRRD0004\ntype: double\ndimension: 2\nspace dimension: 2\nsizes: 1 1\n\
             space directions: (2,0) (0,4)\nendian: big\nencoding: raw\nspace origin: (-1,-2)\n\n";
    let g = read(&file(&dir, "d2.nrrd", h, &0.1f64.to_be_bytes())).unwrap();
    assert_eq!(
        (g.spacing(), g.origin()),
        ([2.0, 4.0, 1.0], [-1.0, -2.0, 0.0])
    );
    assert_eq!(
        (g.values(), g.scalar_type()),
        (&[0.1f32][..], ScalarType::F32)
    );
}

#[test]
fn reads_ascii_and_gzip_with_crlf_headers() {
    let dir = scratch("nrrd-ascii");
    let h = "NRRD0004\r\ntype: short\r\ndimension: 2\r\nsizes: 2 2\r\nencoding: text\r\nline skip: 1\r\n\r\n";
    let g = read(&file(&dir, "t.nrrd", h, b"skip me\n-1 2\n 3\t-4\n")).unwrap();
    assert_eq!(g.values(), &[-1.0, 2.0, 3.0, -4.0]);
    let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    std::io::Write::write_all(&mut gz, &[0, 0, 1, 2, 3, 4]).unwrap();
    let h = U8_2X2.replace("raw", "gz") + "byte skip: 2\n\n";
    let g = read(&file(&dir, "z.nrrd", &h, &gz.finish().unwrap())).unwrap();
    assert_eq!(g.values(), &[1.0, 2.0, 3.0, 4.0]);
}

#[test]
fn reads_detached_data_relative_to_the_header() {
    let dir = scratch("nrrd-detached");
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    std::fs::write(dir.join("sub/d.bin"), [5, 6, 7, 8]).unwrap();
    let h = format!("{U8_2X2}datafile: sub/d.bin\n");
    let g = read(&file(&dir, "h.nhdr", &h, b"")).unwrap();
    assert_eq!(g.values(), &[5.0, 6.0, 7.0, 8.0]);
    let h = format!("{U8_2X2}data file: missing.raw\n");
    expect_error(
        read(&file(&dir, "m.nhdr", &h, b"")),
        ErrorKind::Io,
        "missing.raw",
    );
    expect_error(read(&dir.join("absent.nrrd")), ErrorKind::Io, "absent.nrrd");
}

#[test]
fn header_errors_name_file_line_and_field() {
    let dir = scratch("nrrd-header-errors");
    let cases: &[(&str, &str)] = &[
        ("P5\n", "line 1: not a NRRD file"),
        ("NRRD0006\n", "line 1: not a NRRD file"),
        ("NRRD0004\ntype: uchar\ndimension: 2\nencoding: raw\n\n", "missing required field 'sizes'"),
        ("NRRD0004\ntype: uchar\nsizes: 2 2\nencoding: raw\n\n", "missing required field 'dimension'"),
        ("NRRD0004\ntype: uchar\ndimension: 2\nsizes: 2\nencoding: raw\n\n", "line 4: field 'sizes': expected 2 values"),
        ("NRRD0004\ntype: uchar\ndimension: 2\nsizes: 2 x\nencoding: raw\n\n", "line 4: field 'sizes': \"x\" is not a size"),
        ("NRRD0004\ntype: uchar\ndimension: 2\nsizes: 2 0\nencoding: raw\n\n", "\"0\" is not a size >= 1"),
        ("NRRD0004\ntype: int\ndimension: 1\nsizes: 1\nencoding: raw\n\n", "line 2: field 'type': type \"int\" is not supported"),
        ("NRRD0004\ntype: uchar\ndimension: 4\nsizes: 1 1 1 1\nencoding: raw\n\n", "line 3: field 'dimension': \"4\""),
        ("NRRD0004\ntype: uchar\ndimension: 1\nsizes: 1\nencoding: bzip2\n\n", "field 'encoding': encoding \"bzip2\" is not supported"),
        ("NRRD0004\ntype: uchar\ndimension: 1\nsizes: 1\n\n", "missing required field 'encoding'"),
        ("NRRD0004\ntype: ushort\ndimension: 1\nsizes: 1\nencoding: raw\n\n", "missing field 'endian'"),
        ("NRRD0004\ntype: ushort\ndimension: 1\nsizes: 1\nendian: middle\nencoding: raw\n\n", "field 'endian': \"middle\""),
        ("NRRD0004\ntype: uchar\ndimension: 1\nsizes: 1\nencoding: raw\ncolour: red\n\n", "line 6: unknown field \"colour\""),
        ("NRRD0004\ntype: uchar\ntype: uchar\n\n", "line 3: field \"type\" given twice (first on line 2)"),
        ("NRRD0004\ntype uchar\n\n", "line 2: expected 'field: value'"),
        ("NRRD0004\ntype: uchar\ndimension: 1\nsizes: 1\nencoding: raw\nspacings: 0\n\n", "line 6: field 'spacings': spacing 0 of axis 0"),
        ("NRRD0004\ntype: uchar\ndimension: 1\nsizes: 1\nencoding: raw\nspacings: one\n\n", "\"one\" is not a number"),
        (
            "NRRD0004\ntype: uchar\ndimension: 2\nsizes: 1 1\nencoding: raw\nspace dimension: 2\nspace directions: (1,1) (0,1)\n\n",
            "line 7: field 'space directions': axis 0 points along [1.0, 1.0]; only axis-aligned grids are supported",
        ),
        (
            "NRRD0004\ntype: uchar\ndimension: 2\nsizes: 1 1\nencoding: raw\nspace dimension: 2\nspace directions: (0,1) (1,0)\n\n",
            "only axis-aligned grids",
        ),
        (
            "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 1 1 1\nencoding: raw\nspace dimension: 2\nspace directions: (1,0) (0,1) (0,0)\n\n",
            "axis 2 points along [0.0, 0.0]",
        ),
        (
            "NRRD0004\ntype: uchar\ndimension: 2\nsizes: 1 1\nencoding: raw\nspace dimension: 3\nspace directions: (1,0) (0,1)\n\n",
            "does not have 3 components",
        ),
        (
            "NRRD0004\ntype: uchar\ndimension: 2\nsizes: 1 1\nencoding: raw\nspace directions: (1,0) (0,1)\n\n",
            "line 6: field 'space directions': needs a 'space' or 'space dimension' field",
        ),
        (
            "NRRD0004\ntype: uchar\ndimension: 1\nsizes: 1\nencoding: raw\nspace dimension: 1\nspace directions: [1]\n\n",
            "expected '(x,y,z)' vectors",
        ),
        (
            "NRRD0004\ntype: uchar\ndimension: 1\nsizes: 1\nencoding: raw\nspace: RAS\nspace origin: (0,nan,0)\n\n",
            "field 'space origin': expected one vector of 3 finite numbers",
        ),
        ("NRRD0004\ntype: uchar\ndimension: 1\nsizes: 1\nencoding: raw\nspace: RAST\n\n", "has a time axis"),
        ("NRRD0004\ntype: uchar\ndimension: 1\nsizes: 1\nencoding: raw\nspace: mars\n\n", "unknown space \"mars\""),
        ("NRRD0004\ntype: uchar\ndimension: 1\nsizes: 1\nencoding: raw\nspace: RAS\nspace dimension: 3\n\n", "only one of"),
        ("NRRD0004\ntype: uchar\ndimension: 1\nsizes: 1\nencoding: raw\nbyte skip: -2\n\n", "field 'byte skip': must be >= 0"),
        ("NRRD0004\ntype: uchar\ndimension: 1\nsizes: 1\nencoding: gzip\nbyte skip: -1\n\n", "with raw encoding"),
        ("NRRD0004\ntype: uchar\ndimension: 1\nsizes: 1\nencoding: raw\nline skip: -1\n\n", "field 'line skip': \"-1\" is not a valid integer"),
        ("NRRD0004\ntype: uchar\ndimension: 1\nsizes: 1\nencoding: raw\ndata file: LIST\n\n", "only a single data file"),
        ("NRRD0004\ntype: uchar\ndimension: 1\nsizes: 1\nencoding: raw\ndata file: s%03d.raw 1 9 1\n\n", "no LIST or numbered files"),
        ("NRRD0004\ntype: uchar\ndimension: 1\nsizes: 1\nencoding: raw\n", "no data: the header has no 'data file' field"),
        ("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 99999999999 99999999999 99999999999\nencoding: raw\n\n", "line 4: field 'sizes': [99999999999, 99999999999, 99999999999] samples overflow"),
        (
            "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\nspace: RAS\nspace directions: (1,0,0) none (0,0,1)\n\n",
            "line 7: field 'space directions': axis 1 has direction 'none' and no spacing",
        ),
        (
            "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\nkinds: domain domain\n\n",
            "line 6: field 'kinds': expected 3 values (one per axis), found 2",
        ),
        (
            "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 3 2 2\nencoding: raw\nkinds: RGB-color space space\n\n",
            "line 6: field 'kinds': axis 0 is of kind \"rgb-color\", a component axis",
        ),
        (
            "NRRD0004\ntype: uchar\ndimension: 2\nsizes: 2 2\nencoding: raw\nkinds: space spaceship\n\n",
            "line 6: field 'kinds': \"spaceship\" is not a NRRD axis kind",
        ),
        (
            "NRRD0004\ntype: uchar\ndimension: 2\nsizes: 2 2\nencoding: raw\ncenters: cell\n\n",
            "line 6: field 'centers': expected 2 values (one per axis), found 1",
        ),
        (
            "NRRD0004\ntype: uchar\ndimension: 2\nsizes: 2 2\nencoding: raw\nthicknesses: 1 2 3\n\n",
            "line 6: field 'thicknesses': expected 2 values (one per axis), found 3",
        ),
    ];
    for (i, (header, expected)) in cases.iter().enumerate() {
        assert_read_fails(i, &file(&dir, &format!("h{i}.nrrd"), header, b""), expected);
    }
}

#[test]
fn accepts_per_axis_fields_that_describe_a_scalar_grid() {
    let dir = scratch("nrrd-kinds");
    let h = format!(
        "{U8_2X2}kinds: space Domain\ncenters: cell node\naxis maxs: 1 2\nthicknesses: nan 1\n\n"
    );
    let g = read(&file(&dir, "k.nrrd", &h, &[1, 2, 3, 4])).unwrap();
    assert_eq!(g.values(), &[1.0, 2.0, 3.0, 4.0]);
}

/// The message of the parse error reading `p` gives, which names the data
/// file the header points to.
fn data_error(p: &Path) -> String {
    let e = read(p).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Parse, "{}", e.message);
    e.message
}

/// Bytes this process has read through `read` system calls so far
/// (`rchar` of `/proc/self/io`); `None` where the kernel does not say.
fn bytes_read() -> Option<u64> {
    let io = std::fs::read_to_string("/proc/self/io").ok()?;
    io.lines()
        .find_map(|l| l.strip_prefix("rchar: "))
        .and_then(|v| v.trim().parse().ok())
}

/// Asserts that `read` took less than 1 GiB of `read` calls: the process
/// counter also counts tests running beside this one (the largest, of
/// `io::bounded`, reads 256 MiB), while the unbounded reads this replaces
/// took 1.5 GB (the sparse file) or 2.1 GB (`/dev/zero`).
fn assert_reads_little<T>(what: &str, read: impl FnOnce() -> T) -> T {
    let before = bytes_read();
    let out = read();
    if let (Some(a), Some(b)) = (before, bytes_read()) {
        assert!(b - a < 1 << 30, "{what}: {} bytes read", b - a);
    }
    out
}

/// A header of 3 axes of 12 × 12 × 12 float samples (6,912 bytes), the
/// reproducer of issue 22, reading `data file`.
fn header_6912(data_file: &str, encoding: &str, extra: &str) -> String {
    format!(
        "NRRD0004\ntype: float\ndimension: 3\nsizes: 12 12 12\nendian: little\n\
         encoding: {encoding}\n{extra}data file: {data_file}\n"
    )
}

#[test]
fn headers_are_read_up_to_one_mebibyte() {
    let dir = scratch("nrrd-long-header");
    let comments = format!("# {}\n", "c".repeat(97)).repeat(10_800);
    let h = format!("{U8_2X2}{comments}\n");
    assert!(h.len() > 1 << 20);
    let m = parse_error(&file(&dir, "long.nrrd", &h, &[1, 2, 3, 4]));
    assert!(
        m.ends_with(
            "long.nrrd: the header is longer than 1 MiB without the blank line that ends it"
        ),
        "{m}"
    );
    let h = format!("{U8_2X2}{}\n", &comments[..1000 * 100]);
    assert_eq!(
        read(&file(&dir, "ok.nrrd", &h, &[1, 2, 3, 4]))
            .unwrap()
            .values(),
        &[1.0, 2.0, 3.0, 4.0]
    );
}

#[test]
fn a_sparse_data_file_is_refused_by_its_size_without_reading_it() {
    let dir = scratch("nrrd-sparse");
    let big = dir.join("big.raw");
    let f = std::fs::File::create(&big).unwrap();
    f.set_len(1_500_000_000).unwrap();
    let start = std::time::Instant::now();
    let header = file(&dir, "s.nhdr", &header_6912("big.raw", "raw", ""), b"");
    let m = assert_reads_little("sparse", || data_error(&header));
    assert!(
        m.ends_with(
            "big.raw: too much data: expected 6912 bytes (1728 float32 samples), found 1500000000"
        ),
        "{m}"
    );
    // The size comes from the file system, so this takes microseconds; the
    // bound (generous for a loaded CI machine) fails where 1.5 GB are read.
    assert!(start.elapsed().as_secs_f64() < 2.0, "{:?}", start.elapsed());
    let m = data_error(&file(
        &dir,
        "t.nhdr",
        &header_6912("big.raw", "raw", "byte skip: 1499999000\n"),
        b"",
    ));
    assert!(
        m.ends_with("truncated data: expected 6912 bytes (1728 float32 samples), found 1000"),
        "{m}"
    );
    drop(f);
    std::fs::remove_file(&big).unwrap();
}

#[cfg(unix)]
#[test]
fn endless_devices_are_read_no_further_than_the_header_promises() {
    let dir = scratch("nrrd-devices");
    let zero = "/dev/zero";
    let cases: Vec<(String, String)> = vec![
        (
            header_6912(zero, "raw", ""),
            "/dev/zero: too much data: expected 6912 bytes (1728 float32 samples), found more than 6912".into(),
        ),
        (
            header_6912("/dev/urandom", "raw", ""),
            "/dev/urandom: too much data: expected 6912 bytes (1728 float32 samples), found more than 6912".into(),
        ),
        (
            header_6912(zero, "raw", "byte skip: 100\n"),
            "/dev/zero: too much data: expected 6912 bytes".into(),
        ),
        (
            header_6912(zero, "raw", "byte skip: -1\n"),
            "/dev/zero: byte skip -1 (data at the end of the file) needs a regular file".into(),
        ),
        (
            header_6912(zero, "raw", "line skip: 1\n"),
            "/dev/zero: line skip 1: the skipped lines hold more than 1 MiB".into(),
        ),
        (
            header_6912(zero, "gzip", ""),
            "/dev/zero: gzip data cannot be decompressed".into(),
        ),
        (
            header_6912(zero, "ascii", ""),
            "/dev/zero: more than 1159168 bytes of ascii data for 1728 samples".into(),
        ),
    ];
    for (i, (header, expected)) in cases.iter().enumerate() {
        let start = std::time::Instant::now();
        let p = file(&dir, &format!("z{i}.nhdr"), header, b"");
        let m = assert_reads_little(&format!("case {i}"), || data_error(&p));
        assert!(m.starts_with(expected.as_str()), "case {i}: {m}");
        // Each case reads at most ~1 MiB; 2.1 GB (the old behaviour) takes
        // seconds and /dev/urandom 12 to 18 s. Generous for a loaded machine.
        assert!(
            start.elapsed().as_secs_f64() < 2.0,
            "case {i}: {:?}",
            start.elapsed()
        );
    }
    // The file itself an endless device: the magic line is read (at most
    // the 1 MiB header bound) and refused.
    let m = read(Path::new(zero)).unwrap_err().message;
    assert!(m.starts_with("/dev/zero: line 1: not a NRRD file"), "{m}");
}

#[test]
fn data_errors_say_what_was_expected() {
    let dir = scratch("nrrd-data-errors");
    let f32_hdr =
        "NRRD0004\ntype: float\ndimension: 1\nsizes: 2\nendian: little\nencoding: raw\n\n";
    let nan: Vec<u8> = [1.0f32, f32::NAN]
        .iter()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    let gz_hdr = U8_2X2.replace("raw", "gzip") + "\n";
    let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    std::io::Write::write_all(&mut gz, &[1, 2, 3, 4, 5]).unwrap();
    let long_gz = gz.finish().unwrap();
    let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    std::io::Write::write_all(&mut gz, &[1, 2, 3, 4]).unwrap();
    let gz = gz.finish().unwrap();
    let ascii = U8_2X2.replace("raw", "ascii") + "\n";
    let cases: Vec<(String, Vec<u8>, &str)> = vec![
        (
            format!("{U8_2X2}\n"),
            vec![1, 2, 3],
            "truncated data: expected 4 bytes (4 uint8 samples), found 3",
        ),
        (
            format!("{U8_2X2}\n"),
            vec![1, 2, 3, 4, 5],
            "too much data: expected 4 bytes (4 uint8 samples), found 5",
        ),
        (
            format!("{U8_2X2}byte skip: -1\n\n"),
            vec![1, 2],
            "truncated data: expected 4 bytes",
        ),
        (
            format!("{U8_2X2}byte skip: 9\n\n"),
            vec![1, 2],
            "byte skip 9 goes past the end of the 2 bytes of data",
        ),
        (
            format!("{U8_2X2}line skip: 3\n\n"),
            b"a\nb\n".to_vec(),
            "line skip 3 goes past the end of the data (2 lines)",
        ),
        (f32_hdr.to_string(), nan, "sample 1 is not finite"),
        (
            gz_hdr.clone(),
            vec![1, 2, 3, 4],
            "gzip data cannot be decompressed",
        ),
        (
            gz_hdr.clone(),
            long_gz.clone(),
            "too much data: gzip data decompresses to more than the 4 bytes",
        ),
        (
            gz_hdr.clone(),
            gz[..gz.len() - 4].to_vec(),
            "gzip data cannot be decompressed",
        ),
        (
            gz_hdr,
            [&gz[..gz.len() - 8], &[0; 8]].concat(),
            "gzip data cannot be decompressed",
        ),
        (
            ascii.clone(),
            b"1 2\n3".to_vec(),
            "line 8: data ends after 3 of 4 samples",
        ),
        (
            ascii.clone(),
            b"1 2\n3 256\n".to_vec(),
            "line 8: sample 3 is '256', expected an integer in 0..=255",
        ),
        (
            ascii,
            b"1 2\n3 4\n\n5".to_vec(),
            "line 10: more data than the 4 samples",
        ),
    ];
    for (i, (header, data, expected)) in cases.iter().enumerate() {
        assert_read_fails(
            i,
            &file(&dir, &format!("d{i}.nrrd"), header, data),
            expected,
        );
    }
}

#[test]
fn writes_the_documented_header() {
    let dir = scratch("nrrd-write-header");
    let g = Grid::with_type(
        [2, 1, 1],
        [0.5, -1.0, 1e-30],
        [0.1, 2.0, 3.0],
        vec![1.0, 2.0],
        ScalarType::I16,
    )
    .unwrap();
    let p = dir.join("w.nhdr");
    write(
        &g,
        &p,
        &NrrdWriteOptions {
            encoding: NrrdEncoding::Raw,
            detached: true,
        },
    )
    .unwrap();
    let text = std::fs::read_to_string(&p).unwrap();
    assert_eq!(
        text,
        "NRRD0004\ntype: short\ndimension: 3\nspace dimension: 3\nsizes: 2 1 1\n\
         space directions: (0.1,0,0) (0,2,0) (0,0,3)\nkinds: domain domain domain\nendian: little\n\
         encoding: raw\nspace origin: (0.5,-1,1e-30)\ndata file: w.raw\n"
    );
    assert_eq!(std::fs::read(dir.join("w.raw")).unwrap(), [1, 0, 2, 0]);
    let e = write(
        &g,
        &dir.join("w.raw"),
        &NrrdWriteOptions {
            encoding: NrrdEncoding::Raw,
            detached: true,
        },
    )
    .unwrap_err();
    assert_eq!(e.kind, ErrorKind::InvalidArgument);
    let bad = Grid::with_type([1, 1, 1], [0.0; 3], [1.0; 3], vec![0.5], ScalarType::U16).unwrap();
    assert_eq!(
        write(&bad, &dir.join("b.nrrd"), &Default::default())
            .unwrap_err()
            .kind,
        ErrorKind::InvalidArgument
    );
    let e = write(&g, &dir.join("no/such/dir.nrrd"), &Default::default()).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Io);
}
