//! VTK's numeric array types as the legacy format names them, and its
//! `%XX` encoding of array names.

/// The type names [`Num::from_vtk_name`] accepts, for messages.
pub(super) const NAMES: &str = "char, signed_char, unsigned_char, short, unsigned_short, int, \
     unsigned_int, long, unsigned_long, vtkidtype, vtktypeint64, vtktypeuint64, float or double";

pub(in crate::io::vtk) use crate::io::num::Num;

/// VTK's names of the numeric array types. Sizes are those of VTK's legacy
/// files on Linux (`long` is 64-bit; `vtkidtype` is written as a 32-bit int).
impl Num {
    /// The type of a lower-case legacy type name.
    pub fn from_vtk_name(name: &str) -> Option<Num> {
        Some(match name {
            "char" | "signed_char" => Num::I8,
            "unsigned_char" => Num::U8,
            "short" => Num::I16,
            "unsigned_short" => Num::U16,
            "int" | "vtkidtype" => Num::I32,
            "unsigned_int" => Num::U32,
            "long" | "vtktypeint64" => Num::I64,
            "unsigned_long" | "vtktypeuint64" => Num::U64,
            "float" => Num::F32,
            "double" => Num::F64,
            _ => return None,
        })
    }

    /// Smallest and largest value of an integer type up to 32 bits.
    fn range(self) -> Option<(i64, i64)> {
        match self {
            Num::I8 => Some((i8::MIN.into(), i8::MAX.into())),
            Num::U8 => Some((0, u8::MAX.into())),
            Num::I16 => Some((i16::MIN.into(), i16::MAX.into())),
            Num::U16 => Some((0, u16::MAX.into())),
            Num::I32 => Some((i32::MIN.into(), i32::MAX.into())),
            Num::U32 => Some((0, u32::MAX.into())),
            _ => None,
        }
    }

    /// Parses one ASCII value: an integer in range for the integer types, a
    /// finite number for the float types (`float` values are rounded to f32,
    /// as VTK stores them).
    pub fn parse(self, token: &str) -> Option<f64> {
        match self {
            Num::F32 => token
                .parse::<f32>()
                .ok()
                .filter(|v| v.is_finite())
                .map(f64::from),
            Num::F64 => token.parse::<f64>().ok().filter(|v| v.is_finite()),
            Num::U64 => token.parse::<u64>().ok().map(|v| v as f64),
            Num::I64 => token.parse::<i64>().ok().map(|v| v as f64),
            _ => {
                let v: i64 = token.parse().ok()?;
                let (lo, hi) = self.range()?;
                (lo..=hi).contains(&v).then_some(v as f64)
            }
        }
    }

    /// What [`parse`](Self::parse) accepts, for messages.
    pub fn expected(self) -> String {
        match (self, self.range()) {
            (Num::F32 | Num::F64, _) => "a finite number".into(),
            (_, Some((lo, hi))) => format!("an integer in {lo}..={hi}"),
            _ => "a 64-bit integer".into(),
        }
    }
}

/// `v` as a non-negative integer, if it is one.
pub(super) fn whole(v: f64) -> Option<u64> {
    (v >= 0.0 && v.fract() == 0.0 && v < 18446744073709551616.0).then_some(v as u64)
}

/// Decodes VTK's `%XX` escapes (two hex digits) in an array name.
pub(super) fn decode_name(raw: &str) -> String {
    let b = raw.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        let hex = b
            .get(i + 1..i + 3)
            .filter(|h| h.iter().all(u8::is_ascii_hexdigit));
        match (b[i], hex) {
            (b'%', Some(h)) => {
                let digit = |c: u8| (c as char).to_digit(16).unwrap_or(0) as u8;
                out.push(digit(h[0]) << 4 | digit(h[1]));
                i += 3;
            }
            (c, _) => {
                out.push(c);
                i += 1;
            }
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// Encodes a name as `vtkDataWriter` does: bytes outside `!`..=`~`, `"` and
/// `%` become `%XX`. A name that would read as `NULL_ARRAY` (a placeholder
/// in `FIELD` data) gets its first letter escaped.
pub(super) fn encode_name(name: &str) -> String {
    let mut out = String::with_capacity(name.len());
    for b in name.bytes() {
        match b {
            b'!'..=b'~' if b != b'"' && b != b'%' => out.push(b as char),
            _ => out.push_str(&format!("%{b:02X}")),
        }
    }
    if out == "NULL_ARRAY" {
        out.replace_range(..1, "%4E");
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_through_the_encoding() {
        for name in [
            "temperature",
            "a b",
            "100%",
            "quo\"te",
            "é",
            "NULL_ARRAY",
            "%zz",
        ] {
            let encoded = encode_name(name);
            assert!(
                encoded.bytes().all(|b| (b'!'..=b'~').contains(&b)),
                "{encoded}"
            );
            assert_eq!(decode_name(&encoded), name);
        }
        assert_eq!(encode_name("a b%"), "a%20b%25");
        assert_eq!(encode_name("NULL_ARRAY"), "%4EULL_ARRAY");
        assert_eq!(decode_name("%4"), "%4");
        assert_eq!(decode_name("%+f"), "%+f");
    }

    #[test]
    fn parses_and_decodes_every_type() {
        assert_eq!(Num::I8.parse("-128"), Some(-128.0));
        assert_eq!(Num::U8.parse("256"), None);
        assert_eq!(Num::I32.parse("1.0"), None);
        assert_eq!(
            Num::U64.parse("18446744073709551615"),
            Some(u64::MAX as f64)
        );
        assert_eq!(Num::F32.parse("0.1"), Some(0.1f32 as f64));
        assert_eq!(Num::F32.parse("1e39"), None);
        assert_eq!(Num::F64.parse("nan"), None);
        assert_eq!(Num::I16.decode(&[0xff, 0xfe], true), -2.0);
        assert_eq!(Num::U32.decode(&[0xff; 4], true), u32::MAX as f64);
        assert_eq!(Num::F64.decode(&1.5f64.to_be_bytes(), true), 1.5);
        assert_eq!(Num::from_vtk_name("vtktypeint64"), Some(Num::I64));
        assert_eq!(Num::from_vtk_name("bit"), None);
        assert_eq!(whole(3.0), Some(3));
        assert_eq!((whole(-1.0), whole(0.5)), (None, None));
    }
}
