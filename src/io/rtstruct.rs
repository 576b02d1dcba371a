//! DICOM RT Structure Sets (RTSTRUCT): the regions of interest that
//! radiotherapy planning stores as stacks of planar contours, read with the
//! `dicom-object` crate. An ROI's CLOSED_PLANAR contours (ContourData:
//! x y z triples in patient coordinates, mm) become a [`PolygonStack`]
//! normal to the patient axis along which every contour is flat (z for
//! axial planning), one slice per distinct position, points in the slice's
//! (u, v) frame. Keyhole contours (a hole joined to its outer contour by a
//! channel of zero width, which planning systems write for rings) are split
//! into outer contour and hole where the channel repeats a point. RT
//! contours carry no reliable winding: tile them with
//! [`Orientation::FromNesting`](crate::tiling::Orientation::FromNesting).
//! Files without the Part 10 header (group 0002), like pydicom's test file,
//! are read as Implicit VR Little Endian data sets.

use std::collections::HashMap;
use std::path::Path;

use dicom_dictionary_std::tags;
use dicom_object::{InMemDicomObject, Tag};

use crate::contour::{slice_frame, PolygonStack, Polyline, StackSlice};
use crate::{Error, Result};

/// One region of interest of a structure set.
#[derive(Debug, Clone, PartialEq)]
pub struct Roi {
    /// ROINumber.
    pub number: i64,
    /// ROIName.
    pub name: String,
    /// Contours of any type (CLOSED_PLANAR, POINT, OPEN_PLANAR …).
    pub contours: usize,
    /// Of those, CLOSED_PLANAR ones: what tiling uses.
    pub closed_planar: usize,
    /// ROIVolume as the planning software wrote it (cm³ by the standard),
    /// where present.
    pub volume: Option<f64>,
}

fn open(path: &Path) -> Result<InMemDicomObject> {
    let named = |e: &dyn std::fmt::Display| Error::io(format!("{}: {e}", path.display()));
    match dicom_object::open_file(path) {
        Ok(file) => Ok(file.into_inner()),
        Err(first) => {
            // No Part 10 header: a bare data set in the default transfer
            // syntax.
            let bytes = super::bounded::read_whole(path)?;
            let ts = dicom_transfer_syntax_registry::entries::IMPLICIT_VR_LITTLE_ENDIAN.erased();
            InMemDicomObject::read_dataset_with_ts(&bytes[..], &ts).map_err(|_| named(&first))
        }
    }
}

fn sequence<'a>(
    obj: &'a InMemDicomObject,
    tag: Tag,
    what: &str,
    path: &Path,
) -> Result<&'a [InMemDicomObject]> {
    match obj.element_opt(tag) {
        Ok(Some(e)) => e
            .items()
            .ok_or_else(|| Error::invalid(format!("{}: {what} is not a sequence", path.display()))),
        _ => Ok(&[]),
    }
}

fn text(obj: &InMemDicomObject, tag: Tag) -> Option<String> {
    obj.element_opt(tag)
        .ok()
        .flatten()
        .and_then(|e| e.to_str().ok())
        .map(|s| s.trim().to_string())
}

fn integer(obj: &InMemDicomObject, tag: Tag) -> Option<i64> {
    obj.element_opt(tag)
        .ok()
        .flatten()
        .and_then(|e| e.to_int::<i64>().ok())
}

/// The ROIs of the structure set `path`, in StructureSetROISequence order.
/// Errors: `Io` (unreadable, not DICOM), `InvalidArgument` (not a structure
/// set: no StructureSetROISequence).
pub fn list(path: &Path) -> Result<Vec<Roi>> {
    let obj = open(path)?;
    rois(&obj, path)
}

/// The items of the StructureSetROISequence (one per ROI). Errors:
/// `InvalidArgument` when there is none (not a structure set).
fn roi_items<'a>(obj: &'a InMemDicomObject, path: &Path) -> Result<&'a [InMemDicomObject]> {
    let set = sequence(
        obj,
        tags::STRUCTURE_SET_ROI_SEQUENCE,
        "StructureSetROISequence",
        path,
    )?;
    if set.is_empty() {
        return Err(Error::invalid(format!(
            "{}: not an RT structure set (no StructureSetROISequence)",
            path.display()
        )));
    }
    Ok(set)
}

/// The contours (items of ContourSequence) of ROI `number`.
fn roi_contours<'a>(
    obj: &'a InMemDicomObject,
    number: i64,
    path: &'a Path,
) -> Result<impl Iterator<Item = &'a InMemDicomObject>> {
    let all = sequence(obj, tags::ROI_CONTOUR_SEQUENCE, "ROIContourSequence", path)?;
    Ok(all
        .iter()
        .filter(move |c| integer(c, tags::REFERENCED_ROI_NUMBER) == Some(number))
        .flat_map(move |c| {
            sequence(c, tags::CONTOUR_SEQUENCE, "ContourSequence", path).unwrap_or(&[])
        }))
}

fn rois(obj: &InMemDicomObject, path: &Path) -> Result<Vec<Roi>> {
    roi_items(obj, path)?
        .iter()
        .map(|item| {
            let number = integer(item, tags::ROI_NUMBER).unwrap_or(-1);
            let (mut all, mut closed) = (0, 0);
            for c in roi_contours(obj, number, path)? {
                all += 1;
                closed += usize::from(
                    text(c, tags::CONTOUR_GEOMETRIC_TYPE).as_deref() == Some("CLOSED_PLANAR"),
                );
            }
            Ok(Roi {
                number,
                name: text(item, tags::ROI_NAME).unwrap_or_default(),
                contours: all,
                closed_planar: closed,
                volume: item
                    .element_opt(tags::ROI_VOLUME)
                    .ok()
                    .flatten()
                    .and_then(|e| e.to_float64().ok()),
            })
        })
        .collect()
}

/// The CLOSED_PLANAR contours of the ROI named `name` in `path` as a
/// polygon stack (see the module documentation). POINT contours are
/// skipped. Errors: `Io`; `InvalidArgument` for a name no ROI has (the
/// message lists the names), an ROI without closed contours, an
/// OPEN_PLANAR contour or one not flat along a patient axis (naming it),
/// contours flat along different axes, a non-finite coordinate.
pub fn read_roi(path: &Path, name: &str) -> Result<PolygonStack> {
    let obj = open(path)?;
    let items = roi_items(&obj, path)?;
    let Some(item) = items
        .iter()
        .find(|i| text(i, tags::ROI_NAME).as_deref() == Some(name))
    else {
        let names: Vec<String> = items
            .iter()
            .map(|i| format!("\"{}\"", text(i, tags::ROI_NAME).unwrap_or_default()))
            .collect();
        return Err(Error::invalid(format!(
            "{}: no ROI is named \"{name}\" (the ROIs: {})",
            path.display(),
            names.join(", ")
        )));
    };
    let number = integer(item, tags::ROI_NUMBER).unwrap_or(-1);
    let mut rings: Vec<Vec<[f64; 3]>> = Vec::new();
    for c in roi_contours(&obj, number, path)? {
        let k = rings.len();
        let kind = text(c, tags::CONTOUR_GEOMETRIC_TYPE).unwrap_or_default();
        match kind.as_str() {
            "CLOSED_PLANAR" => {}
            "POINT" => continue,
            other => {
                return Err(Error::invalid(format!(
                    "ROI \"{name}\" contour {k}: {other} (tiling needs CLOSED_PLANAR contours)"
                )))
            }
        }
        let data = c
            .element(tags::CONTOUR_DATA)
            .ok()
            .and_then(|e| e.to_multi_float64().ok())
            .ok_or_else(|| Error::invalid(format!("ROI \"{name}\" contour {k}: no ContourData")))?;
        if data.len() % 3 != 0 || data.iter().any(|x| !x.is_finite()) {
            return Err(Error::invalid(format!(
                "ROI \"{name}\" contour {k}: ContourData is not finite x y z triples"
            )));
        }
        rings.push(data.chunks_exact(3).map(|p| [p[0], p[1], p[2]]).collect());
    }
    if rings.is_empty() {
        return Err(Error::invalid(format!(
            "ROI \"{name}\" has no CLOSED_PLANAR contours"
        )));
    }
    stack_of(name, &rings)
}

/// The stack of planar rings (3D points): the axis along which all are
/// flat, slices by position, keyholes split.
fn stack_of(name: &str, rings: &[Vec<[f64; 3]>]) -> Result<PolygonStack> {
    let extent = rings
        .iter()
        .flatten()
        .flat_map(|p| p.iter().map(|x| x.abs()))
        .fold(1.0, f64::max);
    // Flat: the coordinate's spread is rounding at most.
    let tolerance = 1e-9 * extent;
    let flat_axis = |ring: &[[f64; 3]]| {
        (0..3).rev().find(|&a| {
            let (lo, hi) = ring
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| {
                    (l.min(p[a]), h.max(p[a]))
                });
            hi - lo <= tolerance
        })
    };
    let axis = flat_axis(&rings[0]).ok_or_else(|| {
        Error::invalid(format!(
            "ROI \"{name}\" contour 0: not flat along a patient axis"
        ))
    })?;
    let (u, v) = slice_frame(axis)?;
    let mut by_position: Vec<(f64, Vec<Polyline>)> = Vec::new();
    let mut index: HashMap<u64, usize> = HashMap::new();
    for (k, ring) in rings.iter().enumerate() {
        if flat_axis(ring) != Some(axis) {
            return Err(Error::invalid(format!(
                "ROI \"{name}\" contour {k}: not flat along the axis of contour 0 ({})",
                ["x", "y", "z"][axis]
            )));
        }
        let position = ring[0][axis];
        let slot = *index.entry(position.to_bits()).or_insert_with(|| {
            by_position.push((position, Vec::new()));
            by_position.len() - 1
        });
        let flat: Vec<[f64; 2]> = ring.iter().map(|p| [p[u], p[v]]).collect();
        for part in split_keyholes(flat) {
            by_position[slot].1.push(Polyline {
                closed: true,
                points: part,
            });
        }
    }
    by_position.sort_by(|a, b| a.0.total_cmp(&b.0));
    let slices = by_position
        .into_iter()
        .map(|(position, contours)| StackSlice { position, contours })
        .collect();
    PolygonStack::new(axis, slices)
}

/// Splits a ring at every point it visits twice (not consecutively): a
/// keyhole contour (outer, channel in, hole, channel back out) gives its
/// outer contour and its hole; the channel's two-point pieces are dropped,
/// as is a closing point equal to the first.
pub fn split_keyholes(mut ring: Vec<[f64; 2]>) -> Vec<Vec<[f64; 2]>> {
    ring.dedup();
    if ring.len() > 1 && ring.first() == ring.last() {
        ring.pop();
    }
    let key = |p: &[f64; 2]| [(p[0] + 0.0).to_bits(), (p[1] + 0.0).to_bits()];
    let mut seen: HashMap<[u64; 2], usize> = HashMap::new();
    for (j, p) in ring.iter().enumerate() {
        if let Some(&i) = seen.get(&key(p)) {
            if j > i + 1 {
                let inner = ring[i..j].to_vec();
                let mut outer = ring[j..].to_vec();
                outer.extend_from_slice(&ring[..i]);
                let mut parts = split_keyholes(inner);
                parts.extend(split_keyholes(outer));
                return parts;
            }
        }
        seen.insert(key(p), j);
    }
    if ring.len() >= 3 {
        vec![ring]
    } else {
        Vec::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_keyhole_splits_into_outer_contour_and_hole() {
        // The square [0, 4]² counter-clockwise from (0, 0); at (4, 2) a
        // channel to the hole [1, 3]² (entered at (3, 2), walked
        // clockwise), back out along the channel, and on round the square,
        // the closing point repeated.
        let ring = vec![
            [0.0, 0.0],
            [4.0, 0.0],
            [4.0, 2.0],
            [3.0, 2.0],
            [3.0, 1.0],
            [1.0, 1.0],
            [1.0, 3.0],
            [3.0, 3.0],
            [3.0, 2.0],
            [4.0, 2.0],
            [4.0, 4.0],
            [0.0, 4.0],
            [0.0, 0.0],
        ];
        let mut parts = split_keyholes(ring);
        parts.sort_by_key(|p| p.len());
        assert_eq!(parts.len(), 2);
        assert_eq!(
            parts[0],
            [[3.0, 2.0], [3.0, 1.0], [1.0, 1.0], [1.0, 3.0], [3.0, 3.0]]
        );
        assert_eq!(
            parts[1],
            [[4.0, 2.0], [4.0, 4.0], [0.0, 4.0], [0.0, 0.0], [4.0, 0.0]]
        );
        // A plain ring stays whole.
        let square = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        assert_eq!(split_keyholes(square.clone()), vec![square]);
    }
}
