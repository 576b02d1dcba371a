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
        match self {
            Num::I8 => i8::decode(b, big),
            Num::U8 => u8::decode(b, big),
            Num::I16 => i16::decode(b, big),
            Num::U16 => u16::decode(b, big),
            Num::I32 => i32::decode(b, big),
            Num::U32 => u32::decode(b, big),
            Num::I64 => i64::decode(b, big),
            Num::U64 => u64::decode(b, big),
            Num::F32 => f32::decode(b, big),
            Num::F64 => f64::decode(b, big),
        }
    }
}

/// A primitive number read from its bytes in either byte order.
pub(crate) trait Decode {
    /// Bytes per value.
    const SIZE: usize;

    /// The value of `b` (exactly `SIZE` bytes, big-endian if `big`) as f64:
    /// exact but for 64-bit integers beyond 2^53.
    fn decode(b: &[u8], big: bool) -> f64;
}

macro_rules! impl_decode {
    ($($t:ty),*) => {$(
        impl Decode for $t {
            const SIZE: usize = std::mem::size_of::<$t>();

            #[inline(always)]
            fn decode(b: &[u8], big: bool) -> f64 {
                let a = b.try_into().expect("size-checked bytes");
                (if big {
                    <$t>::from_be_bytes(a)
                } else {
                    <$t>::from_le_bytes(a)
                }) as f64
            }
        }
    )*};
}

impl_decode!(i8, u8, i16, u16, i32, u32, i64, u64, f32, f64);
