//! The error type shared by every module; `ffi` maps its kinds to `tsr_status`.

use std::fmt;

/// What went wrong, independent of the message.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// A required pointer or reference was missing.
    NullArgument,
    /// An argument was out of range, inconsistent or not finite.
    InvalidArgument,
    /// An allocation failed or a size would overflow memory.
    OutOfMemory,
    /// The operating system reported an I/O failure.
    Io,
    /// A file or string was malformed.
    Parse,
    /// The input is geometrically degenerate for the operation.
    Degenerate,
    /// No suitable GPU device is available.
    NoDevice,
    /// A bug in Tessera (a caught panic, a broken invariant).
    Internal,
    /// A progress callback asked to stop.
    Cancelled,
}

/// An error with its kind and a human-readable message.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Error {
    pub kind: ErrorKind,
    pub message: String,
}

/// Result alias used throughout Tessera.
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    pub fn new(kind: ErrorKind, message: impl Into<String>) -> Self {
        Error {
            kind,
            message: message.into(),
        }
    }
    pub fn invalid(message: impl Into<String>) -> Self {
        Self::new(ErrorKind::InvalidArgument, message)
    }
    pub fn parse(message: impl Into<String>) -> Self {
        Self::new(ErrorKind::Parse, message)
    }
    pub fn io(message: impl Into<String>) -> Self {
        Self::new(ErrorKind::Io, message)
    }
    pub fn out_of_memory(message: impl Into<String>) -> Self {
        Self::new(ErrorKind::OutOfMemory, message)
    }
    /// Wraps an OS error with the path it concerns.
    pub fn io_at(path: &std::path::Path, err: std::io::Error) -> Self {
        Self::io(format!("{}: {}", path.display(), err))
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Error {}

/// A number as messages print it: the shortest digits that read back to the
/// same `f64`, in exponent form outside [1e-5, 1e16) — `1e300`, not the
/// 301-digit decimal `{}` would print — and `NaN`, `inf`, `-inf` as such.
/// Works for `f32` too, with `f32`'s own shortest digits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num<T = f64>(pub T);

impl<T: fmt::Display + fmt::LowerExp + Into<f64> + Copy> fmt::Display for Num<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let a = self.0.into().abs();
        if a.is_finite() && a != 0.0 && !(1e-5..1e16).contains(&a) {
            write!(f, "{:e}", self.0)
        } else {
            write!(f, "{}", self.0)
        }
    }
}

/// Numbers printed as [`Num`], comma-separated in parentheses: `(1e300, 0, 2)`.
pub struct Nums<'a>(pub &'a [f64]);

impl fmt::Display for Nums<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("(")?;
        for (i, &v) in self.0.iter().enumerate() {
            if i > 0 {
                f.write_str(", ")?;
            }
            write!(f, "{}", Num(v))?;
        }
        f.write_str(")")
    }
}

/// Test helper: asserts that `r` failed with `kind` and a message
/// containing `part`; returns the error.
#[cfg(test)]
#[track_caller]
pub(crate) fn expect_error<T: fmt::Debug>(r: Result<T>, kind: ErrorKind, part: &str) -> Error {
    let e = r.unwrap_err();
    assert_eq!(e.kind, kind, "{}", e.message);
    assert!(e.message.contains(part), "{}", e.message);
    e
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_print_in_their_shortest_form() {
        let shown = |v: f64| Num(v).to_string();
        assert_eq!(shown(1e300), "1e300");
        assert_eq!(shown(-1.5e-300), "-1.5e-300");
        assert_eq!(shown(5e-324), "5e-324");
        assert_eq!(shown(f64::MAX), "1.7976931348623157e308");
        assert_eq!(shown(0.1), "0.1");
        assert_eq!(shown(123456.0), "123456");
        assert_eq!(shown(0.0), "0");
        assert_eq!(shown(f64::NAN), "NaN");
        assert_eq!(shown(f64::NEG_INFINITY), "-inf");
        assert_eq!(Nums(&[1e300, 2.0, -0.5]).to_string(), "(1e300, 2, -0.5)");
        assert_eq!(Num(f32::MAX).to_string(), "3.4028235e38");
        assert_eq!(Num(0.1f32).to_string(), "0.1");
        for v in [1e300, 5e-324, 0.1, 1e16, 9.999e15, -3.0e-5] {
            assert_eq!(shown(v).parse::<f64>().unwrap(), v, "{v} reads back");
        }
    }
}
