//! The fixed-size numeric types of binary files (VTK legacy arrays, PLY
//! properties); each format names them in its own module.

/// A numeric type of binary data.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Num {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    I64,
    U64,
    F32,
    F64,
}

impl Num {
    /// Bytes per value.
    pub fn size(self) -> usize {
        match self {
            Num::I8 | Num::U8 => 1,
            Num::I16 | Num::U16 => 2,
            Num::I32 | Num::U32 | Num::F32 => 4,
            Num::I64 | Num::U64 | Num::F64 => 8,
        }
    }

    pub fn is_integer(self) -> bool {
        !matches!(self, Num::F32 | Num::F64)
    }

    /// The value of `b` (exactly `size()` bytes, big-endian if `big`) as
    /// f64: exact but for 64-bit integers beyond 2^53.
    pub fn decode(self, b: &[u8], big: bool) -> f64 {
        macro_rules! num {
            ($t:ty) => {{
                let a = b.try_into().expect("size-checked bytes");
                (if big {
                    <$t>::from_be_bytes(a)
                } else {
                    <$t>::from_le_bytes(a)
                }) as f64
            }};
        }
        match self {
            Num::I8 => num!(i8),
            Num::U8 => num!(u8),
            Num::I16 => num!(i16),
            Num::U16 => num!(u16),
            Num::I32 => num!(i32),
            Num::U32 => num!(u32),
            Num::I64 => num!(i64),
            Num::U64 => num!(u64),
            Num::F32 => num!(f32),
            Num::F64 => num!(f64),
        }
    }
}
