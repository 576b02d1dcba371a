//! Samples as files store them: the on-disk types, their binary and text
//! encodings, and assembling decoded samples into a [`Grid`].

use std::fmt::{Display, LowerExp};
use std::io::{self, Write};
use std::path::Path;

use super::num::Decode;
use super::Endian;
use crate::grid::{Grid, ScalarType};
use crate::{Error, ErrorKind, Result};

/// A sample type as stored in a file. `F64` exists only on disk: it is read
/// into f32 and the grid remembers it as [`ScalarType::F32`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum DiskType {
    U8,
    U16,
    I16,
    F32,
    F64,
}

impl DiskType {
    /// Size of one sample in bytes.
    pub fn size(self) -> usize {
        match self {
            DiskType::U8 => 1,
            DiskType::U16 | DiskType::I16 => 2,
            DiskType::F32 => 4,
            DiskType::F64 => 8,
        }
    }

    /// The type the grid remembers.
    pub fn scalar_type(self) -> ScalarType {
        match self {
            DiskType::U8 => ScalarType::U8,
            DiskType::U16 => ScalarType::U16,
            DiskType::I16 => ScalarType::I16,
            DiskType::F32 | DiskType::F64 => ScalarType::F32,
        }
    }

    /// Smallest and largest value of an integer type; `None` for floats.
    fn integer_range(self) -> Option<(f32, f32)> {
        match self {
            DiskType::U8 => Some((0.0, 255.0)),
            DiskType::U16 => Some((0.0, 65535.0)),
            DiskType::I16 => Some((-32768.0, 32767.0)),
            DiskType::F32 | DiskType::F64 => None,
        }
    }

    /// Whether `v` is a value of this type (any finite value for floats).
    fn holds(self, v: f32) -> bool {
        match self.integer_range() {
            Some((lo, hi)) => v.fract() == 0.0 && (lo..=hi).contains(&v),
            None => v.is_finite(),
        }
    }

    /// Name used in messages.
    pub fn name(self) -> &'static str {
        match self {
            DiskType::U8 => "uint8",
            DiskType::U16 => "uint16",
            DiskType::I16 => "int16",
            DiskType::F32 => "float32",
            DiskType::F64 => "float64",
        }
    }
}

impl From<ScalarType> for DiskType {
    fn from(t: ScalarType) -> Self {
        match t {
            ScalarType::U8 => DiskType::U8,
            ScalarType::U16 => DiskType::U16,
            ScalarType::I16 => DiskType::I16,
            ScalarType::F32 => DiskType::F32,
        }
    }
}

/// Number of bytes `count` samples of `ty` occupy, or a parse error for
/// `file` when that overflows.
pub(crate) fn byte_count(file: &Path, count: usize, ty: DiskType) -> Result<usize> {
    count.checked_mul(ty.size()).ok_or_else(|| {
        Error::parse(format!(
            "{}: {count} samples of {} overflow memory",
            file.display(),
            ty.name()
        ))
    })
}

/// Decodes `bytes` (exactly a whole number of samples) into f32.
pub(crate) fn decode(bytes: &[u8], ty: DiskType, endian: Endian) -> Result<Vec<f32>> {
    let n = bytes.len() / ty.size();
    let mut out = crate::grid::sample_buffer(n)?;
    let big = endian == Endian::Big;
    // Exact: every u16, i16 and f32 is an f64, and f64 → f32 rounds once.
    fn run<T: Decode>(bytes: &[u8], big: bool, out: &mut Vec<f32>) {
        out.extend(
            bytes
                .chunks_exact(T::SIZE)
                .map(|c| T::decode(c, big) as f32),
        );
    }
    match ty {
        DiskType::U8 => out.extend(bytes.iter().map(|&b| b as f32)),
        DiskType::U16 => run::<u16>(bytes, big, &mut out),
        DiskType::I16 => run::<i16>(bytes, big, &mut out),
        DiskType::F32 => run::<f32>(bytes, big, &mut out),
        DiskType::F64 => run::<f64>(bytes, big, &mut out),
    }
    Ok(out)
}

/// Checks that every value is representable in `ty` (integer-valued and in
/// range for the integer types), so that writing it loses nothing.
pub(crate) fn check_representable(values: &[f32], ty: ScalarType) -> Result<()> {
    let ty = DiskType::from(ty);
    match values.iter().position(|&v| !ty.holds(v)) {
        Some(i) => Err(Error::invalid(format!(
            "sample {i} ({}) is not representable as {}; \
             the grid's scalar type does not fit its values",
            values[i],
            ty.name()
        ))),
        None => Ok(()),
    }
}

/// Writes `values` as binary samples of `ty` in byte order `endian`; the
/// values must have passed [`check_representable`]. Encodes in chunks so no
/// copy of the whole grid is made.
pub(crate) fn write_binary(
    w: &mut dyn Write,
    values: &[f32],
    ty: ScalarType,
    endian: Endian,
) -> io::Result<()> {
    let mut buf = Vec::with_capacity(CHUNK * ty.size());
    for chunk in values.chunks(CHUNK) {
        buf.clear();
        encode(chunk, ty, endian, &mut buf);
        w.write_all(&buf)?;
    }
    Ok(())
}

/// Samples encoded per write by [`write_binary`].
const CHUNK: usize = 1 << 16;

fn encode(values: &[f32], ty: ScalarType, endian: Endian, out: &mut Vec<u8>) {
    let big = endian == Endian::Big;
    macro_rules! run {
        ($t:ty) => {
            for &v in values {
                let x = v as $t;
                out.extend_from_slice(&if big {
                    x.to_be_bytes()
                } else {
                    x.to_le_bytes()
                });
            }
        };
    }
    match ty {
        ScalarType::U8 => out.extend(values.iter().map(|&v| v as u8)),
        ScalarType::U16 => run!(u16),
        ScalarType::I16 => run!(i16),
        ScalarType::F32 => run!(f32),
    }
}

/// Writes `values` as text, `per_line` samples to a line, each in a form
/// that parses back to exactly the same value.
pub(crate) fn write_text(
    w: &mut dyn Write,
    values: &[f32],
    ty: ScalarType,
    per_line: usize,
) -> io::Result<()> {
    for row in values.chunks(per_line.max(1)) {
        let mut line = String::with_capacity(row.len() * 12);
        for (i, &v) in row.iter().enumerate() {
            if i > 0 {
                line.push(' ');
            }
            match ty {
                ScalarType::F32 => line.push_str(&fmt_float(v)),
                _ => line.push_str(&(v as i32).to_string()),
            }
        }
        line.push('\n');
        w.write_all(line.as_bytes())?;
    }
    Ok(())
}

/// Parses one text sample of type `ty`; `None` when the token is not a finite
/// number representable in `ty` (integer types need integer values).
pub(crate) fn parse_text(token: &str, ty: DiskType) -> Option<f32> {
    let v = match ty {
        DiskType::F32 => token.parse::<f32>().ok()?,
        _ => {
            let wide = token.parse::<f64>().ok()?;
            if ty.integer_range().is_some() && wide.fract() != 0.0 {
                return None;
            }
            wide as f32
        }
    };
    ty.holds(v).then_some(v)
}

/// A human-readable description of what [`parse_text`] expects.
pub(crate) fn text_expectation(ty: DiskType) -> String {
    match ty.integer_range() {
        Some((lo, hi)) => format!("an integer in {lo}..={hi}"),
        None => format!("a finite {} number", ty.name()),
    }
}

/// Formats a float so that parsing the text gives back exactly `v`: the
/// shortest round-trip digits, in exponent form for very large or small values.
pub(crate) fn fmt_float<T: Display + LowerExp + Into<f64> + Copy>(v: T) -> String {
    let a = v.into().abs();
    if a != 0.0 && !(1e-5..1e16).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// Builds the grid a file describes. Axes with negative spacing are flipped
/// (origin moved to the other end, samples reversed) so every world position
/// keeps its value. Validation failures become parse errors naming `file`.
pub(crate) fn to_grid(
    file: &Path,
    dims: [usize; 3],
    mut origin: [f64; 3],
    mut spacing: [f64; 3],
    mut values: Vec<f32>,
    ty: DiskType,
) -> Result<Grid> {
    let consistent = !values.is_empty()
        && dims.iter().try_fold(1usize, |n, &d| n.checked_mul(d)) == Some(values.len());
    for a in 0..3 {
        if spacing[a] < 0.0 && consistent {
            origin[a] += spacing[a] * (dims[a] - 1) as f64;
            spacing[a] = -spacing[a];
            flip(&mut values, dims, a);
        }
    }
    Grid::with_type(dims, origin, spacing, values, ty.scalar_type()).map_err(|e| match e.kind {
        ErrorKind::OutOfMemory => e,
        _ => Error::parse(format!("{}: {}", file.display(), e.message)),
    })
}

/// Reverses the samples along `axis`.
fn flip(values: &mut [f32], dims: [usize; 3], axis: usize) {
    let index = |p: [usize; 3]| p[0] + dims[0] * (p[1] + dims[1] * p[2]);
    for k in 0..dims[2] {
        for j in 0..dims[1] {
            for i in 0..dims[0] {
                let p = [i, j, k];
                if 2 * p[axis] + 1 < dims[axis] {
                    let mut q = p;
                    q[axis] = dims[axis] - 1 - p[axis];
                    values.swap(index(p), index(q));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decodes_both_byte_orders() {
        let v = decode(&[1, 2, 0xff, 0xfe], DiskType::I16, Endian::Big).unwrap();
        assert_eq!(v, [258.0, -2.0]);
        let v = decode(&[1, 2, 0xff, 0xfe], DiskType::U16, Endian::Little).unwrap();
        assert_eq!(v, [513.0, 65279.0]);
        let v = decode(&1.5f64.to_be_bytes(), DiskType::F64, Endian::Big).unwrap();
        assert_eq!(v, [1.5]);
    }

    #[test]
    fn encode_round_trips_and_checks_range() {
        let vals = [-32768.0, 0.0, 32767.0];
        let mut b = Vec::new();
        write_binary(&mut b, &vals, ScalarType::I16, Endian::Big).unwrap();
        assert_eq!(b, [0x80, 0, 0, 0, 0x7f, 0xff]);
        assert_eq!(decode(&b, DiskType::I16, Endian::Big).unwrap(), vals);
        assert!(check_representable(&vals, ScalarType::I16).is_ok());
        let e = check_representable(&[1.0, 2.5], ScalarType::U8).unwrap_err();
        assert!(
            e.message
                .contains("sample 1 (2.5) is not representable as uint8"),
            "{}",
            e.message
        );
        assert!(check_representable(&[65536.0], ScalarType::U16).is_err());
    }

    #[test]
    fn writes_text_rows() {
        let mut b = Vec::new();
        write_text(&mut b, &[1.0, 0.1, 1e-30], ScalarType::F32, 2).unwrap();
        assert_eq!(String::from_utf8(b).unwrap(), "1 0.1\n1e-30\n");
        let mut b = Vec::new();
        write_text(&mut b, &[-3.0, 7.0], ScalarType::I16, 4).unwrap();
        assert_eq!(b, b"-3 7\n");
    }

    #[test]
    fn parses_text_samples() {
        assert_eq!(parse_text("255", DiskType::U8), Some(255.0));
        assert_eq!(parse_text("256", DiskType::U8), None);
        assert_eq!(parse_text("1.5", DiskType::I16), None);
        assert_eq!(parse_text("1.0000000001", DiskType::U8), None);
        assert_eq!(parse_text("-7", DiskType::I16), Some(-7.0));
        assert_eq!(parse_text("1e9", DiskType::U16), None);
        assert_eq!(parse_text("nan", DiskType::F32), None);
        assert_eq!(parse_text("1e300", DiskType::F64), None);
        assert_eq!(parse_text("0.1", DiskType::F32), Some(0.1f32));
    }

    #[test]
    fn formats_floats_for_exact_round_trip() {
        for v in [0.1f64, 1e-300, 1e300, 123456.789, -0.0, 5e-324] {
            assert_eq!(fmt_float(v).parse::<f64>().unwrap(), v);
        }
        assert_eq!(fmt_float(1e-300), "1e-300");
        assert_eq!(fmt_float(0.5), "0.5");
        for v in [0.1f32, f32::MAX, f32::MIN_POSITIVE, 1.0 / 3.0] {
            assert_eq!(fmt_float(v).parse::<f32>().unwrap(), v);
        }
    }

    #[test]
    fn negative_spacing_flips_the_axis() {
        let p = Path::new("f");
        let g = to_grid(
            p,
            [3, 2, 1],
            [0.0; 3],
            [-1.0, 2.0, 1.0],
            vec![0., 1., 2., 3., 4., 5.],
            DiskType::F32,
        )
        .unwrap();
        assert_eq!(g.origin(), [-2.0, 0.0, 0.0]);
        assert_eq!(g.spacing(), [1.0, 2.0, 1.0]);
        assert_eq!(g.values(), &[2., 1., 0., 5., 4., 3.]);
        let e = to_grid(
            p,
            [1, 1, 1],
            [0.0; 3],
            [0.0, 1.0, 1.0],
            vec![0.0],
            DiskType::U8,
        )
        .unwrap_err();
        assert_eq!(e.kind, ErrorKind::Parse);
        assert!(e.message.starts_with("f: grid spacing"), "{}", e.message);
    }
}
