//! What the tetrahedral-mesh writers ([`tetgen`](super::tetgen),
//! [`vtk::ugrid`](super::vtk::ugrid)) require of a [`TetData`], and the
//! capped allocation their readers use.

use crate::tet::TetData;
use crate::{Error, Result};

/// Checks that `data` can be written and read back unchanged: finite
/// coordinates, vertex indices below the point count, one attribute value and
/// marker per point (per tet, per face), and, when `finite_attributes`, finite
/// attribute values (text formats carry no NaN or infinity).
pub(crate) fn check_writable(data: &TetData, finite_attributes: bool) -> Result<()> {
    let n = data.points.len();
    if let Some(i) = data
        .points
        .iter()
        .position(|p| !p.iter().all(|c| c.is_finite()))
    {
        let p = data.points[i];
        return Err(Error::invalid(format!(
            "point {i} has a non-finite coordinate ({}, {}, {})",
            p[0], p[1], p[2]
        )));
    }
    in_range("tet", &data.tets, n)?;
    in_range("face", &data.faces, n)?;
    let arrays = [
        ("point", &data.point_attributes, n),
        ("tet", &data.tet_attributes, data.tets.len()),
    ];
    for (what, list, len) in arrays {
        for a in list {
            if a.values.len() != len {
                return Err(Error::invalid(format!(
                    "{what} attribute {:?} has {} values for {len} {what}s",
                    a.name,
                    a.values.len()
                )));
            }
            if let Some(i) = a
                .values
                .iter()
                .position(|v| finite_attributes && !v.is_finite())
            {
                return Err(Error::invalid(format!(
                    "{what} attribute {:?} has the non-finite value {} at {what} {i}; \
                     text formats carry finite values only",
                    a.name, a.values[i]
                )));
            }
        }
    }
    let markers = [
        ("point", &data.point_markers, n),
        ("face", &data.face_markers, data.faces.len()),
    ];
    for (what, m, len) in markers {
        if let Some(m) = m.as_ref().filter(|m| m.len() != len) {
            return Err(Error::invalid(format!(
                "{} {what} markers for {len} {what}s",
                m.len()
            )));
        }
    }
    Ok(())
}

/// Checks that every vertex index of `list` is below `n`.
fn in_range<const K: usize>(what: &str, list: &[[u32; K]], n: usize) -> Result<()> {
    let mut all = list
        .iter()
        .enumerate()
        .flat_map(|(i, e)| e.iter().map(move |&v| (i, v)));
    match all.find(|&(_, v)| v as usize >= n) {
        Some((i, v)) => Err(Error::invalid(format!(
            "{what} {i} refers to point {v}, but there are only {n} points"
        ))),
        None => Ok(()),
    }
}

/// An empty vector with room for `count` items, but never more than
/// `bytes / min_item_bytes + 1`: a file of `bytes` bytes cannot hold more
/// items, so a bogus count in a header cannot make a reader allocate much.
pub(crate) fn reserve<T>(
    count: usize,
    bytes: usize,
    min_item_bytes: usize,
    what: &str,
) -> Result<Vec<T>> {
    let cap = count.min((bytes / min_item_bytes.max(1)).saturating_add(1));
    let mut v = Vec::new();
    v.try_reserve_exact(cap)
        .map_err(|_| Error::out_of_memory(format!("cannot allocate {cap} {what}")))?;
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::attributes::NamedArray;
    use crate::ErrorKind;

    fn tet() -> TetData {
        TetData {
            points: vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            tets: vec![[0, 1, 2, 3]],
            ..Default::default()
        }
    }

    /// Spoils a valid mesh in one way.
    type Change = fn(&mut TetData);

    #[test]
    fn accepts_consistent_data_and_names_what_is_wrong() {
        assert!(check_writable(&tet(), true).is_ok());
        let cases: [(Change, &str); 7] = [
            (
                |d| d.points[2][1] = f64::NAN,
                "point 2 has a non-finite coordinate (0, NaN, 0)",
            ),
            (
                |d| d.tets.push([0, 1, 2, 4]),
                "tet 1 refers to point 4, but there are only 4 points",
            ),
            (|d| d.faces.push([7, 1, 2]), "face 0 refers to point 7"),
            (
                |d| {
                    d.point_attributes.push(NamedArray {
                        name: "t".into(),
                        values: vec![0.0; 3],
                    })
                },
                "point attribute \"t\" has 3 values for 4 points",
            ),
            (
                |d| {
                    d.tet_attributes.push(NamedArray {
                        name: "r".into(),
                        values: vec![f64::INFINITY],
                    })
                },
                "tet attribute \"r\" has the non-finite value inf at tet 0",
            ),
            (
                |d| d.point_markers = Some(vec![1]),
                "1 point markers for 4 points",
            ),
            (
                |d| d.face_markers = Some(vec![1]),
                "1 face markers for 0 faces",
            ),
        ];
        for (change, expected) in cases {
            let mut d = tet();
            change(&mut d);
            let e = check_writable(&d, true).unwrap_err();
            assert_eq!(e.kind, ErrorKind::InvalidArgument);
            assert!(e.message.contains(expected), "{}", e.message);
        }
        let mut d = tet();
        d.tet_attributes.push(NamedArray {
            name: "r".into(),
            values: vec![f64::NAN],
        });
        assert!(check_writable(&d, false).is_ok());
    }

    #[test]
    fn reservations_are_capped_by_file_size() {
        let v: Vec<f64> = reserve(usize::MAX, 100, 2, "values").unwrap();
        assert!(v.capacity() >= 51 && v.capacity() < 1000);
        let v: Vec<f64> = reserve(3, 1 << 20, 2, "values").unwrap();
        assert!(v.capacity() >= 3 && v.capacity() < 100);
    }
}
