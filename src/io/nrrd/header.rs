//! Parsing a NRRD header into what the reader needs: sample type, dims,
//! geometry and where and how the data is stored.

use std::path::{Path, PathBuf};

use super::fields::{Field, Fields};
use super::NrrdEncoding;
use crate::io::samples::DiskType;
use crate::io::text::{at, Tokens};
use crate::io::Endian;
use crate::{Error, Result};

/// A parsed header. Axes beyond `dimension` have size 1, spacing 1, origin 0.
#[derive(Debug)]
pub(super) struct Header {
    pub ty: DiskType,
    pub dims: [usize; 3],
    /// Signed spacing per axis, world units (negative: the axis is flipped).
    pub spacing: [f64; 3],
    /// World position of sample (0, 0, 0).
    pub origin: [f64; 3],
    /// Byte order of binary data (irrelevant for 1-byte samples and ascii).
    pub endian: Endian,
    pub encoding: NrrdEncoding,
    /// Bytes to skip before the data; -1 for raw: the data ends the file.
    pub byte_skip: i64,
    /// Lines to skip before the data (and before the byte skip).
    pub line_skip: usize,
    /// The detached data file, resolved against the header's directory.
    pub data_file: Option<PathBuf>,
    /// The line where attached data starts (after the blank line); `None`
    /// when the header ends at the end of the file.
    pub attached: Option<usize>,
}

/// Spellings of the supported sample types (teem's list).
const TYPES: [(&[&str], DiskType); 5] = [
    (
        &["uchar", "unsigned char", "uint8", "uint8_t"],
        DiskType::U8,
    ),
    (
        &[
            "ushort",
            "unsigned short",
            "unsigned short int",
            "uint16",
            "uint16_t",
        ],
        DiskType::U16,
    ),
    (
        &[
            "short",
            "short int",
            "signed short",
            "signed short int",
            "int16",
            "int16_t",
        ],
        DiskType::I16,
    ),
    (&["float"], DiskType::F32),
    (&["double"], DiskType::F64),
];

/// Axis kinds of the NRRD specification that a scalar grid's axes may have
/// (`stub` and `scalar` are axes of one sample).
const DOMAIN_KINDS: [&str; 7] = ["domain", "space", "time", "???", "none", "stub", "scalar"];

/// Axis kinds that make an axis a list of components of one value.
const COMPONENT_KINDS: [&str; 26] = [
    "list",
    "point",
    "vector",
    "covariant-vector",
    "normal",
    "complex",
    "2-vector",
    "3-color",
    "rgb-color",
    "hsv-color",
    "xyz-color",
    "4-color",
    "rgba-color",
    "3-vector",
    "3-gradient",
    "3-normal",
    "4-vector",
    "quaternion",
    "2d-symmetric-matrix",
    "2d-masked-symmetric-matrix",
    "2d-matrix",
    "2d-masked-matrix",
    "3d-symmetric-matrix",
    "3d-masked-symmetric-matrix",
    "3d-matrix",
    "3d-masked-matrix",
];

/// Parses the header at the start of `bytes`, the start of `file`: its
/// lines up to and including the blank line that ends it, if any.
pub(super) fn parse(file: &Path, bytes: &[u8]) -> Result<Header> {
    let mut lines = Tokens::new(bytes, 1);
    let magic = lines.rest_of_line().unwrap_or("");
    let version = magic.strip_prefix("NRRD000").unwrap_or("");
    if !matches!(version, "1" | "2" | "3" | "4" | "5") {
        let shown: String = magic.chars().take(32).collect();
        return Err(at(
            file,
            1,
            format!("not a NRRD file: expected NRRD0001 to NRRD0005, found {shown:?}"),
        ));
    }
    let mut fields = Fields::new(file);
    let mut attached = None;
    loop {
        let line = lines.line();
        let Some(text) = lines.rest_of_line() else {
            break;
        };
        if text.is_empty() {
            attached = Some(lines.line());
            break;
        }
        if !text.starts_with('#') {
            fields.add(text, line)?;
        }
    }
    fields.header(attached)
}

impl Fields<'_> {
    fn header(&self, attached: Option<usize>) -> Result<Header> {
        let dim = match self.required(Field::Dimension)?.parse::<usize>() {
            Ok(d @ 1..=3) => d,
            _ => {
                let value = self.get(Field::Dimension).unwrap_or("");
                return Err(self.err(
                    Field::Dimension,
                    format!(
                        "{value:?} is not supported: only 1, 2 or 3 axes of scalars can be read"
                    ),
                ));
            }
        };
        let ty = self.sample_type()?;
        let positive = |w: &str| w.parse::<usize>().ok().filter(|&s| s > 0);
        let sizes = self
            .list(Field::Sizes, dim, "a size >= 1", positive)?
            .ok_or_else(|| self.missing(Field::Sizes))?;
        let mut dims = [1; 3];
        dims[..dim].copy_from_slice(&sizes);
        if dims
            .iter()
            .try_fold(ty.size(), |n, &d| n.checked_mul(d))
            .is_none()
        {
            return Err(self.err(Field::Sizes, format!("{sizes:?} samples overflow memory")));
        }
        let encoding = self.encoding()?;
        let byte_skip = self.integer::<i64>(Field::ByteSkip)?.unwrap_or(0);
        if byte_skip < -1 || (byte_skip == -1 && encoding != NrrdEncoding::Raw) {
            return Err(self.err(
                Field::ByteSkip,
                "must be >= 0, or -1 (data at the end of the file) with raw encoding",
            ));
        }
        let (spacing, origin) = self.geometry(dim)?;
        self.check_per_axis(dim)?;
        Ok(Header {
            ty,
            dims,
            spacing,
            origin,
            endian: self.endian(ty, encoding)?,
            encoding,
            byte_skip,
            line_skip: self.integer::<usize>(Field::LineSkip)?.unwrap_or(0),
            data_file: self.data_file()?,
            attached,
        })
    }

    /// Checks the per-axis fields the reader does not use: one entry per
    /// axis, each of the kind the specification allows, and no axis whose
    /// kind makes it a component (vector, colour, matrix) axis, which a
    /// scalar grid cannot hold.
    fn check_per_axis(&self, dim: usize) -> Result<()> {
        let kind = |w: &str| {
            let w = w.to_ascii_lowercase();
            match (
                DOMAIN_KINDS.contains(&w.as_str()),
                COMPONENT_KINDS.contains(&w.as_str()),
            ) {
                (true, _) => Some(Ok(())),
                (false, true) => Some(Err(w)),
                _ => None,
            }
        };
        let kinds = self.list(Field::Kinds, dim, "a NRRD axis kind", kind)?;
        if let Some((a, Err(k))) = kinds.iter().flatten().enumerate().find(|(_, k)| k.is_err()) {
            return Err(self.err(
                Field::Kinds,
                format!(
                    "axis {a} is of kind {k:?}, a component axis; only grids of scalars \
                     (axes of kind domain, space, time, ???, none, stub or scalar) can be read"
                ),
            ));
        }
        let center = |w: &str| {
            ["cell", "node", "???", "none"]
                .contains(&w.to_ascii_lowercase().as_str())
                .then_some(())
        };
        self.list(Field::Centers, dim, "cell, node, ??? or none", center)?;
        let number = |w: &str| w.parse::<f64>().ok();
        self.list(Field::AxisMaxs, dim, "a number", number)?;
        self.list(Field::Thicknesses, dim, "a number", number)?;
        Ok(())
    }

    fn sample_type(&self) -> Result<DiskType> {
        let value = self.required(Field::Type)?;
        let name = value
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ")
            .to_ascii_lowercase();
        match TYPES
            .iter()
            .find(|(names, _)| names.contains(&name.as_str()))
        {
            Some(&(_, ty)) => Ok(ty),
            None => Err(self.err(
                Field::Type,
                format!(
                    "type {value:?} is not supported \
                     (use unsigned char, unsigned short, short, float or double)"
                ),
            )),
        }
    }

    fn encoding(&self) -> Result<NrrdEncoding> {
        let value = self.required(Field::Encoding)?;
        Ok(match value.to_ascii_lowercase().as_str() {
            "raw" => NrrdEncoding::Raw,
            "gzip" | "gz" => NrrdEncoding::Gzip,
            "ascii" | "text" | "txt" => NrrdEncoding::Ascii,
            _ => {
                return Err(self.err(
                    Field::Encoding,
                    format!("encoding {value:?} is not supported (use raw, gzip or ascii)"),
                ))
            }
        })
    }

    fn endian(&self, ty: DiskType, encoding: NrrdEncoding) -> Result<Endian> {
        match self
            .get(Field::Endian)
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("little") => Ok(Endian::Little),
            Some("big") => Ok(Endian::Big),
            Some(value) => Err(self.err(
                Field::Endian,
                format!("{value:?} is neither little nor big"),
            )),
            None if ty.size() > 1 && encoding != NrrdEncoding::Ascii => Err(Error::parse(format!(
                "{}: missing field 'endian', required for {}-byte samples in {encoding:?} encoding",
                self.file.display(),
                ty.size()
            ))),
            None => Ok(Endian::Little),
        }
    }

    fn data_file(&self) -> Result<Option<PathBuf>> {
        let Some(value) = self.get(Field::DataFile) else {
            return Ok(None);
        };
        let words: Vec<&str> = value.split_whitespace().collect();
        if value.is_empty() || words[0] == "LIST" || (words.len() >= 4 && words[0].contains('%')) {
            return Err(self.err(
                Field::DataFile,
                format!(
                    "{value:?} is not supported: only a single data file can be read \
                     (no LIST or numbered files)"
                ),
            ));
        }
        Ok(Some(
            self.file.parent().unwrap_or(Path::new("")).join(value),
        ))
    }
}
