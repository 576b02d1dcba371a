//! The fields of a NRRD header as written: recorded line by line, then
//! looked up with messages that name the file, line and field.

use std::path::Path;

use crate::io::text::at;
use crate::{Error, Result};

/// The fields the reader uses or checks; every other field of the
/// specification is accepted and ignored.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Field {
    Dimension,
    Type,
    Sizes,
    Endian,
    Encoding,
    Spacings,
    AxisMins,
    Space,
    SpaceDimension,
    SpaceOrigin,
    SpaceDirections,
    DataFile,
    LineSkip,
    ByteSkip,
    Kinds,
    Centers,
    AxisMaxs,
    Thicknesses,
}

const FIELDS: usize = 18;

impl Field {
    /// `Some(Some(field))` for a used field, `Some(None)` for a known field
    /// that is ignored, `None` for a name the specification does not define.
    fn lookup(name: &str) -> Option<Option<Field>> {
        Some(Some(match name {
            "dimension" => Field::Dimension,
            "type" => Field::Type,
            "sizes" => Field::Sizes,
            "endian" => Field::Endian,
            "encoding" => Field::Encoding,
            "spacings" => Field::Spacings,
            "axis mins" | "axismins" => Field::AxisMins,
            "space" => Field::Space,
            "space dimension" => Field::SpaceDimension,
            "space origin" => Field::SpaceOrigin,
            "space directions" => Field::SpaceDirections,
            "data file" | "datafile" => Field::DataFile,
            "line skip" | "lineskip" => Field::LineSkip,
            "byte skip" | "byteskip" => Field::ByteSkip,
            "kinds" => Field::Kinds,
            "centers" | "centerings" => Field::Centers,
            "axis maxs" | "axismaxs" => Field::AxisMaxs,
            "thicknesses" => Field::Thicknesses,
            "content" | "min" | "max" | "old min" | "oldmin" | "old max" | "oldmax" | "labels"
            | "units" | "space units" | "measurement frame" | "sample units" | "sampleunits"
            | "number" | "block size" | "blocksize" => return Some(None),
            _ => return None,
        }))
    }

    fn name(self) -> &'static str {
        match self {
            Field::Dimension => "dimension",
            Field::Type => "type",
            Field::Sizes => "sizes",
            Field::Endian => "endian",
            Field::Encoding => "encoding",
            Field::Spacings => "spacings",
            Field::AxisMins => "axis mins",
            Field::Space => "space",
            Field::SpaceDimension => "space dimension",
            Field::SpaceOrigin => "space origin",
            Field::SpaceDirections => "space directions",
            Field::DataFile => "data file",
            Field::LineSkip => "line skip",
            Field::ByteSkip => "byte skip",
            Field::Kinds => "kinds",
            Field::Centers => "centers",
            Field::AxisMaxs => "axis maxs",
            Field::Thicknesses => "thicknesses",
        }
    }
}

/// One field's value and the line it was on.
type Entry<'a> = Option<(&'a str, usize)>;

/// The collected fields of one header, interpreted field by field.
pub(super) struct Fields<'a> {
    pub file: &'a Path,
    fields: [Entry<'a>; FIELDS],
}

impl<'a> Fields<'a> {
    pub fn new(file: &'a Path) -> Self {
        Fields {
            file,
            fields: [None; FIELDS],
        }
    }

    /// Records the `field: value` or `key:=value` line `text`.
    pub fn add(&mut self, text: &'a str, line: usize) -> Result<()> {
        let field_at = text
            .find(": ")
            .or_else(|| text.ends_with(':').then(|| text.len() - 1));
        let (name, value) = match (field_at, text.find(":=")) {
            (_, Some(kv)) if field_at.is_none_or(|f| kv < f) => return Ok(()),
            (Some(f), _) => (text[..f].trim().to_ascii_lowercase(), text[f + 1..].trim()),
            _ => {
                return Err(at(
                    self.file,
                    line,
                    format!("expected 'field: value' or 'key:=value', found {text:?}"),
                ))
            }
        };
        let field = match Field::lookup(&name) {
            None => return Err(at(self.file, line, format!("unknown field {name:?}"))),
            Some(None) => return Ok(()),
            Some(Some(f)) => f,
        };
        if let Some((_, first)) = self.fields[field as usize] {
            return Err(at(
                self.file,
                line,
                format!("field {name:?} given twice (first on line {first})"),
            ));
        }
        self.fields[field as usize] = Some((value, line));
        Ok(())
    }

    pub fn get(&self, f: Field) -> Option<&'a str> {
        self.fields[f as usize].map(|e| e.0)
    }

    /// An error about field `f`, at its line.
    pub fn err(&self, f: Field, message: impl std::fmt::Display) -> Error {
        let line = self.fields[f as usize].map_or(0, |e| e.1);
        at(self.file, line, format!("field '{}': {message}", f.name()))
    }

    pub fn missing(&self, f: Field) -> Error {
        let file = self.file.display();
        Error::parse(format!("{file}: missing required field '{}'", f.name()))
    }

    pub fn required(&self, f: Field) -> Result<&'a str> {
        self.get(f).ok_or_else(|| self.missing(f))
    }

    /// Exactly `n` whitespace-separated items, each parsed by `item`.
    pub fn list<T>(
        &self,
        f: Field,
        n: usize,
        what: &str,
        item: impl Fn(&str) -> Option<T>,
    ) -> Result<Option<Vec<T>>> {
        let Some(value) = self.get(f) else {
            return Ok(None);
        };
        let words: Vec<&str> = value.split_whitespace().collect();
        if words.len() != n {
            let found = words.len();
            return Err(self.err(
                f,
                format!("expected {n} values (one per axis), found {found}"),
            ));
        }
        let parse = |w: &&str| item(w).ok_or_else(|| self.err(f, format!("{w:?} is not {what}")));
        words
            .iter()
            .map(parse)
            .collect::<Result<Vec<T>>>()
            .map(Some)
    }

    pub fn integer<T: std::str::FromStr>(&self, f: Field) -> Result<Option<T>> {
        self.get(f)
            .map(|v| {
                v.parse()
                    .map_err(|_| self.err(f, format!("{v:?} is not a valid integer here")))
            })
            .transpose()
    }
}
